#include <gtest/gtest.h>

#include <iostream>

#include "c2c/eval/param_error.h"
#include "c2c/fit/select_surface.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/normals.h"
#include "c2c/synth/sample_surface.h"

namespace c2c {
namespace {

std::vector<Eigen::Vector3d> pca_normals(const std::vector<Eigen::Vector3d>& pts) {
  const KnnIndex index(pts);
  return estimate_normals(pts, knn_graph(pts, index, {.k = 16}));
}

// A mixed random sample: all five kinds, coverage from 30 degrees to full, noise 0 to 0.5% of the
// size, random poses; normals estimated from the noisy points as a scan pipeline would.
TEST(SelectSurface, CorrectKindOnAMixedRandomSample) {
  std::mt19937_64 rng(2001);
  std::uniform_real_distribution<double> u(0, 1);
  int correct = 0, total = 0;
  std::string misses;
  for (int trial = 0; trial < 200; ++trial) {
    const auto kind = static_cast<SurfaceKind>(trial % 5);
    const Surface truth = synth::random_surface(kind, 1.0, rng);
    const double coverage =
        kind == SurfaceKind::kPlane ? 1.0 : 30.0 / 360 + (1 - 30.0 / 360) * u(rng);
    const double size = synth::surface_size(truth);
    const double noise = 0.005 * u(rng) * size;
    const synth::Sample s = synth::sample_surface(truth, coverage, 1500, noise, rng);
    const auto sel = select_surface({s.points, pca_normals(s.points)});
    ASSERT_TRUE(sel);
    ++total;
    if (kind_of(sel->best.surface) == kind)
      ++correct;
    else
      misses += kind_name(kind) + "->" + kind_name(kind_of(sel->best.surface)) + " (coverage " +
                std::to_string(coverage) + ", noise " + std::to_string(noise / size) + ")\n";
  }
  // At most 4 misses in 200: a regression floor (measured above it here), not a geometric bound.
  EXPECT_GE(correct, 0.98 * total) << misses;
  std::cout << "correct kind: " << correct << " of " << total << "\n" << misses;
}

TEST(SelectSurface, NoisyPlaneIsNeverUpgraded) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const Surface truth = synth::random_surface(SurfaceKind::kPlane, 1.0, rng);
    const synth::Sample s = synth::sample_surface(truth, 1.0, 3000, 0.005 * 2, rng);
    for (bool given_noise : {false, true}) {
      SelectOptions opt;
      if (given_noise) opt.noise = 0.01;
      const auto sel = select_surface({s.points, pca_normals(s.points)}, opt);
      ASSERT_TRUE(sel);
      EXPECT_EQ(kind_of(sel->best.surface), SurfaceKind::kPlane) << "trial " << trial;
    }
  }
}

// The wall of a hole 16 mm across in a 4-mm plate, at the noise of a plate scanned whole
// (0.3 mm): a sphere follows this band within the noise, but its second curvature is not
// resolved and the cylinder, which fits better, must win.
TEST(SelectSurface, ShortCylinderBandStaysACylinder) {
  std::mt19937_64 rng(31);
  std::normal_distribution<double> n(0, 0.3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Eigen::Vector3d> pts;
    for (int k = 0; k < 3000; ++k) {
      const double a = 2 * 3.14159265358979 * u(rng), z = 4 * u(rng), r = 8 + n(rng);
      pts.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
    SelectOptions opt;
    opt.noise = 0.3;
    const auto sel = select_surface({pts, pca_normals(pts)}, opt);
    ASSERT_TRUE(sel);
    ASSERT_EQ(kind_of(sel->best.surface), SurfaceKind::kCylinder) << "trial " << trial;
    // sigma 0.3 over the trial's points: the radius scatters by sigma / sqrt(n), well under 0.05.
    EXPECT_NEAR(std::get<Cylinder>(sel->best.surface).radius, 8, 0.05);
  }
}

// A 1-m table seen by a depth camera: 1.5-mm noise and a calibration warp bending it by 5 mm
// at its corners (a bowl of radius 50 m). Against the random noise alone a sphere or cylinder
// explains the warp far better, but no designer draws a 50-m sphere over a 1-m table: the plane
// wins, and the report can say why the curved kinds could not. A real bend stays: a 0.3-m
// cylinder seen over 60 degrees of its wall (extent 0.4 m) is a cylinder.
TEST(SelectSurface, WarpedPlaneIsAPlaneAndARealBendStaysCurved) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n(0, 0.0015);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector3d> table;
  for (int k = 0; k < 4000; ++k) {
    const double x = u(rng), y = u(rng);
    table.emplace_back(x, y, 0.01 * (x * x + y * y) + n(rng));
  }
  SelectOptions opt;
  opt.noise = 0.0015;
  const auto sel = select_surface({table, pca_normals(table)}, opt);
  ASSERT_TRUE(sel);
  EXPECT_EQ(kind_of(sel->best.surface), SurfaceKind::kPlane);
  bool vetoed_sphere = false;
  for (std::size_t i = 0; i < sel->candidates.size(); ++i)
    if (kind_of(sel->candidates[i].surface) == SurfaceKind::kSphere)
      vetoed_sphere = sel->vetoes[i].find("over 10 times the points' extent") != std::string::npos;
  EXPECT_TRUE(vetoed_sphere);
  opt.reject_degenerate = false;  // what the score alone would choose: curvature for the warp
  const auto unvetoed = select_surface({table, pca_normals(table)}, opt);
  ASSERT_TRUE(unvetoed);
  EXPECT_NE(kind_of(unvetoed->best.surface), SurfaceKind::kPlane);

  std::vector<Eigen::Vector3d> wall;
  for (int k = 0; k < 4000; ++k) {
    const double a = (u(rng) + 0.5) * 3.14159265358979 / 3, r = 0.3 + n(rng);
    wall.emplace_back(r * std::cos(a), r * std::sin(a), u(rng) * 0.2);
  }
  SelectOptions wall_opt;
  wall_opt.noise = 0.0015;
  const auto bend = select_surface({wall, pca_normals(wall)}, wall_opt);
  ASSERT_TRUE(bend);
  ASSERT_EQ(kind_of(bend->best.surface), SurfaceKind::kCylinder);
  // Over a 60-degree arc the radius rests on the sagitta: its standard error is ~23 sigma /
  // sqrt(n) = 0.6 mm (the centre trades off against it); 5 mm is ~9 of those.
  EXPECT_NEAR(std::get<Cylinder>(bend->best.surface).radius, 0.3, 0.005);
}

TEST(SelectSurface, DegenerateSurfacesForTheirExtent) {
  const double deg = 3.14159265358979 / 180;
  // Either side of each rule: radius over 10 times the extent (11, 9; the tube 150 over 10 x 10),
  // cone half-angle under 1 or over 80 degrees, torus tube over its major radius.
  EXPECT_TRUE(degenerate_for(Cylinder{{0, 0, 0}, {0, 0, 1}, 11}, 1.0));
  EXPECT_FALSE(degenerate_for(Cylinder{{0, 0, 0}, {0, 0, 1}, 9}, 1.0));
  EXPECT_TRUE(degenerate_for(Sphere{{0, 0, 0}, 11}, 1.0));
  EXPECT_TRUE(degenerate_for(Cone{{0, 0, 0}, {0, 0, 1}, 0.5 * deg}, 1.0));
  EXPECT_TRUE(degenerate_for(Cone{{0, 0, 0}, {0, 0, 1}, 85 * deg}, 1.0));
  EXPECT_FALSE(degenerate_for(Cone{{0, 0, 0}, {0, 0, 1}, 45 * deg}, 1.0));
  EXPECT_TRUE(degenerate_for(Torus{{0, 0, 0}, {0, 0, 1}, 1, 2}, 10.0));
  EXPECT_FALSE(degenerate_for(Torus{{0, 0, 0}, {0, 0, 1}, 2, 1}, 10.0));
  EXPECT_TRUE(degenerate_for(Torus{{0, 0, 0}, {0, 0, 1}, 200, 150}, 10.0));
  EXPECT_FALSE(degenerate_for(Plane{{0, 0, 0}, {0, 0, 1}}, 1.0));
}

TEST(SelectSurface, AlgebraicMethodsChooseTooOnCleanData) {
  std::mt19937_64 rng(12);
  for (FitMethod m : {FitMethod::kSeedSvd, FitMethod::kSeedSvdSimple, FitMethod::kTaubin}) {
    for (SurfaceKind kind :
         {SurfaceKind::kPlane, SurfaceKind::kSphere, SurfaceKind::kCylinder, SurfaceKind::kCone}) {
      const Surface truth = synth::random_surface(kind, 1.0, rng);
      const synth::Sample s = synth::sample_surface(truth, 0.7, 800, 0.0, rng);
      SelectOptions opt;
      opt.method = m;
      const auto sel = select_surface({s.points, {}}, opt);
      ASSERT_TRUE(sel);
      EXPECT_EQ(kind_of(sel->best.surface), kind) << kind_name(kind) << " method " << int(m);
    }
  }
}

}  // namespace
}  // namespace c2c
