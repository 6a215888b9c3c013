#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "c2c/core/draws.h"
#include "c2c/eval/param_error.h"
#include "c2c/fit/fit_primitives.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/normals.h"
#include "c2c/synth/sample_surface.h"

namespace c2c {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
const SurfaceKind kKinds[] = {SurfaceKind::kPlane, SurfaceKind::kSphere, SurfaceKind::kCylinder,
                              SurfaceKind::kCone, SurfaceKind::kTorus};

// Normals as a scan pipeline has them: PCA over 16 neighbours of the noisy points.
std::vector<Eigen::Vector3d> pca_normals(const std::vector<Eigen::Vector3d>& pts) {
  const KnnIndex index(pts);
  return estimate_normals(pts, knn_graph(pts, index, {.k = 16}));
}

TEST(GeometricFit, ZeroNoiseExactInRandomPosesAndScales) {
  std::mt19937_64 rng(2024);
  for (double scale : {1e-3, 1e-1, 1.0, 37.0, 1e3}) {
    for (SurfaceKind kind : kKinds) {
      for (int trial = 0; trial < 4; ++trial) {
        const Surface truth = synth::random_surface(kind, scale, rng);
        const synth::Sample s = synth::sample_surface(truth, 1.0, 500, 0.0, rng, scale);
        const auto r = fit_kind(kind, {s.points, s.normals});
        ASSERT_TRUE(r) << kind_name(kind) << " scale " << scale;
        const eval::ParamError e = eval::compare_surfaces(r->surface, truth, s.size);
        // Noise-free: the fit converges to the truth up to rounding; 1e-6 (of the size, relative,
        // radians) and an rms of 1e-9 of the size are margins over that, not measurements.
        EXPECT_LT(e.position, 1e-6) << kind_name(kind) << " scale " << scale;
        EXPECT_LT(e.radius, 1e-6) << kind_name(kind) << " scale " << scale;
        EXPECT_LT(e.angle, 1e-6) << kind_name(kind) << " scale " << scale;
        EXPECT_LT(r->rms, 1e-9 * s.size) << kind_name(kind);
      }
    }
  }
}

// ISO 10360-6 style reference data: points on the exact surface displaced along the normals by
// residuals orthogonal to the Jacobian's columns, so the generating parameters are the
// least-squares optimum; residuals reach 1% of the size.
TEST(GeometricFit, Iso10360ReferenceDataRecoversGeneratingParameters) {
  std::mt19937_64 rng(10360);
  std::normal_distribution<double> g(0, 1);
  for (SurfaceKind kind : kKinds) {
    for (double coverage : {1.0, 0.3}) {
      const Surface truth = synth::random_surface(kind, 1.0, rng);
      synth::Sample s = synth::sample_surface(truth, coverage, 600, 0.0, rng);
      const Eigen::MatrixXd j = residual_jacobian(truth, s.points);
      Eigen::VectorXd e(s.points.size());
      for (auto& x : e) x = g(rng);
      e -= j * j.colPivHouseholderQr().solve(e);  // orthogonal to the column space
      e *= 0.01 * s.size / e.cwiseAbs().maxCoeff();
      for (std::size_t i = 0; i < s.points.size(); ++i) s.points[i] += e[i] * s.normals[i];
      // Orthogonal by construction: rounding only.
      ASSERT_LT((residual_jacobian(truth, s.points).transpose() * e).norm(), 1e-12 * s.size);
      const auto r = fit_kind(kind, {s.points, s.normals});
      ASSERT_TRUE(r) << kind_name(kind);
      const eval::ParamError err = eval::compare_surfaces(r->surface, truth, s.size);
      // The optimum is the truth by construction, so only where the solver stops (a step gaining
      // under 1e-10 of the cost) is measured; 1e-8 is a margin for it, not derived.
      EXPECT_LT(err.position, 1e-8) << kind_name(kind) << " coverage " << coverage;
      EXPECT_LT(err.radius, 1e-8) << kind_name(kind) << " coverage " << coverage;
      EXPECT_LT(err.angle, 1e-8) << kind_name(kind) << " coverage " << coverage;
    }
  }
}

struct NoiseCase {
  double coverage;
  double radius_tol;  // relative
  double angle_tol;   // degrees
};

// Noise 0.1% of the object size, normals estimated from the noisy points; 20 seeded trials each.
// Radii scatter by ~1e-4 of themselves at this noise (~3e-4 for a thin torus tube), axes by
// ~1e-4 rad: 0.2% and 0.2 degree (3.5e-3 rad) are several times that; half views scatter more.
TEST(GeometricFit, NoiseFullAndHalfCoverage) {
  for (const NoiseCase c : {NoiseCase{1.0, 0.002, 0.2}, NoiseCase{0.5, 0.005, 0.5}}) {
    for (SurfaceKind kind :
         {SurfaceKind::kSphere, SurfaceKind::kCylinder, SurfaceKind::kCone, SurfaceKind::kTorus}) {
      std::mt19937_64 rng(77 + static_cast<int>(kind));
      for (int trial = 0; trial < 20; ++trial) {
        const Surface truth = synth::random_surface(kind, 1.0, rng);
        const double size = synth::surface_size(truth);
        const synth::Sample s = synth::sample_surface(truth, c.coverage, 2000, 0.001 * size, rng);
        const auto r = fit_kind(kind, {s.points, pca_normals(s.points)});
        ASSERT_TRUE(r) << kind_name(kind);
        const eval::ParamError e = eval::compare_surfaces(r->surface, truth, s.size);
        // The cone's "radius" is its half-angle: the tolerance applies to it in radians / rad.
        EXPECT_LT(e.radius, kind == SurfaceKind::kCone ? c.angle_tol * kDeg : c.radius_tol)
            << kind_name(kind) << " coverage " << c.coverage;
        EXPECT_LT(e.angle, c.angle_tol * kDeg) << kind_name(kind) << " coverage " << c.coverage;
      }
    }
  }
}

TEST(GeometricFit, PartialViews) {
  std::mt19937_64 rng(30);
  // A 30-degree arc of a cylinder: radius within 2% at 0.1% noise.
  for (int trial = 0; trial < 20; ++trial) {
    const Surface truth = synth::random_surface(SurfaceKind::kCylinder, 1.0, rng);
    const double size = synth::surface_size(truth);
    const synth::Sample s = synth::sample_surface(truth, 30.0 / 360, 2000, 0.001 * size, rng);
    const auto r = fit_cylinder({s.points, pca_normals(s.points)});
    ASSERT_TRUE(r);
    // A 30-degree arc fixes the radius by its sagitta only: a relative SE of sqrt(45) sigma /
    // (sqrt(n) a^2 r) with a = 15 degrees, sigma = 0.4% of r: 0.9%. 2% is ~2.3 SE, tight.
    EXPECT_LT(eval::compare_surfaces(r->surface, truth, s.size).radius, 0.02);
  }
  // A cap of 10% of a sphere, a quarter of a torus, a third of a cone band, at 0.1% noise.
  struct Partial {
    SurfaceKind kind;
    double coverage;
  };
  for (const Partial p : {Partial{SurfaceKind::kSphere, 0.1}, Partial{SurfaceKind::kTorus, 0.25},
                          Partial{SurfaceKind::kCone, 0.3}}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Surface truth = synth::random_surface(p.kind, 1.0, rng);
      const double size = synth::surface_size(truth);
      const synth::Sample s = synth::sample_surface(truth, p.coverage, 2000, 0.001 * size, rng);
      const auto r = fit_kind(p.kind, {s.points, pca_normals(s.points)});
      ASSERT_TRUE(r) << kind_name(p.kind);
      const eval::ParamError e = eval::compare_surfaces(r->surface, truth, s.size);
      // By the sagitta as above the sphere cap (37 degrees) and torus quarter fix radii to ~1e-3 of
      // themselves; 2% leaves room. The cone's 1 degree and the axes' are margins, not derived.
      EXPECT_LT(e.radius, p.kind == SurfaceKind::kCone ? 1 * kDeg : 0.02) << kind_name(p.kind);
      EXPECT_LT(e.angle, 1 * kDeg) << kind_name(p.kind);
    }
  }
}

TEST(GeometricFit, RobustLossIgnoresOutliers) {
  std::mt19937_64 rng(5);
  const Surface truth = Sphere{Eigen::Vector3d(1, 2, 3), 2.0};
  synth::Sample s = synth::sample_surface(truth, 0.5, 2000, 0.002, rng);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int i = 0; i < 200; ++i) s.points[i] = Eigen::Vector3d(1, 2, 3) + draw_vector(u, rng);
  const auto plain = fit_sphere({s.points, {}});
  const auto robust = fit_sphere({s.points, {}}, {.huber_scale = 0.006});
  ASSERT_TRUE(plain && robust);
  // The 10% outliers sit ~3.8 from the centre on average: least squares moves the radius ~9%.
  // Huber at 0.006 caps each one's pull: a bias of ~200 x 0.006 / 1800 = 7e-4, 3.5e-4 of r.
  EXPECT_GT(eval::compare_surfaces(plain->surface, truth, 4).radius, 0.01);
  EXPECT_LT(eval::compare_surfaces(robust->surface, truth, 4).radius, 0.002);
}

TEST(GeometricFit, StandardErrorsMatchTheScatterOfRepeatedFits) {
  std::mt19937_64 rng(8);
  const Surface truth = Cylinder{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1.0};
  std::vector<double> radii, reported;
  for (int trial = 0; trial < 40; ++trial) {
    const synth::Sample s = synth::sample_surface(truth, 0.5, 500, 0.01, rng);
    const auto r = fit_cylinder({s.points, s.normals});
    ASSERT_TRUE(r);
    radii.push_back(std::get<Cylinder>(r->surface).radius);
    for (const auto& [name, v] : r->std_errors)
      if (name == "radius") reported.push_back(v);
  }
  ASSERT_EQ(reported.size(), radii.size());
  double mean = 0, var = 0, rep = 0;
  for (double x : radii) mean += x / radii.size();
  for (double x : radii) var += (x - mean) * (x - mean) / (radii.size() - 1);
  for (double x : reported) rep += x / reported.size();
  // A standard deviation from n trials scatters by 1/sqrt(2(n-1)) of itself: 35% is about three
  // times that for the trials here.
  EXPECT_NEAR(rep, std::sqrt(var), 0.35 * std::sqrt(var));
}

TEST(PlaneFit, SeedDegenerateCaseAndTinyExtent) {
  // The scanner faces the plane x = 0: every x is exactly zero.
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) pts.emplace_back(0.0, 0.1 * i, -0.3 * j);
  auto r = fit_plane(pts);
  ASSERT_TRUE(r);
  const Plane& p = std::get<Plane>(r->surface);
  // Every x is exactly zero: the fit is exact up to rounding.
  EXPECT_LT((p.normal - Eigen::Vector3d(1, 0, 0)).norm(), 1e-14);
  EXPECT_LT(std::abs(p.point.x()), 1e-14);
  EXPECT_LT(r->max_error, 1e-14);
  // Axis-aligned with a tiny extent far from the origin.
  pts.clear();
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) pts.emplace_back(1e6 + 1e-6 * i, 5.0, 1e-6 * j);
  r = fit_plane(pts);
  ASSERT_TRUE(r);
  // y = 5 exactly: the normal is exact up to rounding; x near 1e6 carries its ulp (1.2e-10)
  // of rounding, so a max error of 1e-9 is under ten of those.
  EXPECT_NEAR(std::abs(std::get<Plane>(r->surface).normal.y()), 1.0, 1e-12);
  EXPECT_LT(r->max_error, 1e-9);
  // Collinear points define no plane.
  EXPECT_FALSE(fit_plane(std::vector<Eigen::Vector3d>{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}));
}

}  // namespace
}  // namespace c2c
