#include "c2c/fit/surface.h"

#include <gtest/gtest.h>

#include "c2c/eval/param_error.h"
#include "c2c/synth/sample_surface.h"

namespace c2c {
namespace {

const SurfaceKind kKinds[] = {SurfaceKind::kPlane, SurfaceKind::kSphere, SurfaceKind::kCylinder,
                              SurfaceKind::kCone,  SurfaceKind::kTorus,  SurfaceKind::kBSpline};

TEST(Surface, DistanceNormalProjectionAgree) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0, 0.05);
  for (SurfaceKind kind : kKinds) {
    const Surface s = synth::random_surface(kind, 1.0, rng);
    const synth::Sample on = synth::sample_surface(s, 1.0, 200, 0.0, rng);
    for (std::size_t i = 0; i < on.points.size(); ++i) {
      const Eigen::Vector3d& p0 = on.points[i];
      // Noise 0: the sample is on the surface up to rounding, ~1e-15 at coordinates of a few units;
      // 1e-12 here and in the next two checks leaves room for the torus's and cone's formulas.
      EXPECT_NEAR(signed_distance(s, p0), 0, 1e-12) << kind_name(kind);
      // Moving along the outward normal by t gives signed distance t.
      const double t = g(rng);
      const Eigen::Vector3d p = p0 + t * surface_normal(s, p0);
      EXPECT_NEAR(signed_distance(s, p), t, 1e-12) << kind_name(kind);
      EXPECT_NEAR((project(s, p) - p0).norm(), 0, 1e-12) << kind_name(kind);
      // The normal is the distance's gradient.
      const double h = 1e-6;
      Eigen::Vector3d grad;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
        grad[k] = (signed_distance(s, p + e) - signed_distance(s, p - e)) / (2 * h);
      }
      // Central difference, h = 1e-6: rounding ~1e-16 / h = 1e-10, truncation ~h^2 / r^2, ~3e-11
      // at the smallest radius here (0.2, a torus's minor); 1e-6 is well above both.
      EXPECT_NEAR((grad - surface_normal(s, p)).norm(), 0, 1e-6) << kind_name(kind);
    }
  }
}

TEST(Surface, KindsAndParameterCounts) {
  EXPECT_EQ(kind_name(SurfaceKind::kTorus), "torus");
  // Plane: normal (2) and offset; torus: centre (3), axis (2) and two radii.
  EXPECT_EQ(parameter_count(SurfaceKind::kPlane), 3);
  EXPECT_EQ(parameter_count(SurfaceKind::kTorus), 7);
  EXPECT_EQ(kind_of(Surface{Cone{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.3}}),
            SurfaceKind::kCone);
}

}  // namespace
}  // namespace c2c
