#include "c2c/neigh/scan_stats.h"

#include <gtest/gtest.h>

#include "c2c/core/draws.h"
#include "c2c/neigh/knn_index.h"
#include "test_util.h"

namespace c2c {
namespace {

TEST(ScanStats, SpacingOfARegularGrid) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) pts.emplace_back(0.5 * i, 0.5 * j, 2.0);
  const ScanStats s = compute_scan_stats(pts, KnnIndex(pts));
  // Exact up to rounding: the grid's spacing is 0.5, its points lie on one plane (noise only
  // rounding, ~1e-14 at these coordinates) and its diagonal runs from (0, 0) to (29.5, 29.5).
  EXPECT_NEAR(s.spacing, 0.5, 1e-12);
  EXPECT_LT(s.noise, 1e-9);
  EXPECT_NEAR(s.bbox.diagonal(), std::sqrt(2.0) * 29.5, 1e-9);
}

// Noise estimates within 20% of the true sigma over several noise levels and seeds.
// The median of 20,000 local variances of 19 degrees of freedom each (k = 24 neighbours, 6
// quadratic terms) has a sampling error under 1% of sigma; 20% is a wide margin over it.
class NoiseEstimate : public ::testing::TestWithParam<double> {};

TEST_P(NoiseEstimate, NoisyPlane) {
  const double sigma = GetParam();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    std::normal_distribution<double> g(0, sigma);
    const Eigen::Vector3d n = test::random_unit(rng);
    const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
    std::vector<Eigen::Vector3d> pts(20000);
    for (auto& p : pts) {
      const double h = g(rng), y = u(rng), x = u(rng);  // in the order gcc drew them (core/draws.h)
      p = Eigen::Vector3d(10, 20, 30) + x * a + y * b + h * n;
    }
    const ScanStats s = compute_scan_stats(pts, KnnIndex(pts));
    EXPECT_NEAR(s.noise, sigma, 0.2 * sigma) << "seed " << seed;
  }
}

TEST_P(NoiseEstimate, NoisySphere) {
  const double sigma = GetParam();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0, sigma);
    std::vector<Eigen::Vector3d> pts(20000);
    for (auto& p : pts) {
      const Eigen::Vector3d d = test::random_unit(rng);
      p = (1.0 + g(rng)) * d;  // unit sphere, noise along the normal
    }
    const ScanStats s = compute_scan_stats(pts, KnnIndex(pts));
    EXPECT_NEAR(s.noise, sigma, 0.2 * sigma) << "seed " << seed;
  }
}

// Noise from 0.05% to 0.5% of the size; spacing is about 1.4% (plane) and 1.3% (sphere).
INSTANTIATE_TEST_SUITE_P(Sigmas, NoiseEstimate, ::testing::Values(0.0005, 0.002, 0.005));

}  // namespace
}  // namespace c2c
