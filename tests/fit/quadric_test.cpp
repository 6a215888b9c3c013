#include "c2c/fit/quadric.h"

#include <gtest/gtest.h>

#include "c2c/eval/param_error.h"
#include "c2c/synth/sample_surface.h"

namespace c2c {
namespace {

std::optional<Surface> reading_of(const Quadric& q, SurfaceKind kind,
                                  std::span<const Eigen::Vector3d> pts) {
  for (const Surface& s : quadric_surfaces(q, pts))
    if (kind_of(s) == kind) return s;
  return std::nullopt;
}

// The seed's method and Taubin's recover sphere, cylinder and cone parameters from noise-free
// points in random poses, in both bases, partial views included.
TEST(Quadric, NoiseFreeQuadricsAreRecoveredByEveryMethod) {
  std::mt19937_64 rng(99);
  for (SurfaceKind kind : {SurfaceKind::kSphere, SurfaceKind::kCylinder, SurfaceKind::kCone}) {
    for (double coverage : {1.0, 0.4}) {
      for (int trial = 0; trial < 3; ++trial) {
        const double scale = trial == 0 ? 1e-3 : trial == 1 ? 1.0 : 1e3;
        const Surface truth = synth::random_surface(kind, scale, rng);
        const synth::Sample s = synth::sample_surface(truth, coverage, 400, 0.0, rng, scale);
        for (int method = 0; method < 3; ++method) {
          const auto q = method == 0   ? fit_quadric_seed(s.points, QuadricBasis::kSimple)
                         : method == 1 ? fit_quadric_seed(s.points, QuadricBasis::kPratt)
                                       : fit_quadric_taubin(s.points);
          ASSERT_TRUE(q);
          const auto got = reading_of(*q, kind, s.points);
          ASSERT_TRUE(got) << kind_name(kind) << " method " << method << " coverage " << coverage;
          const eval::ParamError e = eval::compare_surfaces(*got, truth, s.size);
          // Noise-free points: every method is exact up to rounding, amplified by the
          // conditioning of a partial view; 1e-6 (of the size, relative, radians) is a margin.
          EXPECT_LT(e.position, 1e-6) << kind_name(kind) << " method " << method;
          EXPECT_LT(e.radius, 1e-6) << kind_name(kind) << " method " << method;
          EXPECT_LT(e.angle, 1e-6) << kind_name(kind) << " method " << method;
        }
      }
    }
  }
}

TEST(Quadric, UnreasonableReadingsAreRejected) {
  const std::vector<Eigen::Vector3d> pts = {{0, 0, 1.5}, {1, 0, 1.5}, {0, 1, 1.6}};
  // The control, so that an empty answer cannot pass: x^2 + y^2 - 1 = 0 reads as the unit cylinder
  // about z and, with one zero eigenvalue, as no sphere.
  const Quadric cylinder{Eigen::Vector3d(1, 1, 0).asDiagonal(), Eigen::Vector3d::Zero(), -1.0};
  const auto c = reading_of(cylinder, SurfaceKind::kCylinder, pts);
  ASSERT_TRUE(c);
  // An exact quadric: radius and axis come out of its eigen-decomposition up to rounding.
  EXPECT_NEAR(std::get<Cylinder>(*c).radius, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(std::get<Cylinder>(*c).axis_dir.z()), 1.0, 1e-12);
  EXPECT_FALSE(reading_of(cylinder, SurfaceKind::kSphere, pts));
  // -x^2 - y^2 + z^2 + 1 = 0, a hyperboloid of two sheets, is no sphere (eigenvalues of both signs)
  // and no cylinder of real radius.
  const Quadric sheets{Eigen::Vector3d(-1, -1, 1).asDiagonal(), Eigen::Vector3d::Zero(), 1.0};
  EXPECT_FALSE(reading_of(sheets, SurfaceKind::kSphere, pts));
  EXPECT_FALSE(reading_of(sheets, SurfaceKind::kCylinder, pts));
}

TEST(Quadric, SampsonDistanceOfASphere) {
  const Quadric q{Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), -1.0};  // unit sphere
  // |r^2 - 1| / 2r at r = 1.01 and 0.99 is 0.00995 and 0.01005: the first-order error is 5e-5.
  EXPECT_NEAR(q.approx_distance(Eigen::Vector3d(1.01, 0, 0)), 0.01, 1e-4);
  EXPECT_NEAR(q.approx_distance(Eigen::Vector3d(0, 0.99, 0)), 0.01, 1e-4);
}

}  // namespace
}  // namespace c2c
