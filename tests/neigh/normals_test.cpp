#include "c2c/neigh/normals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "c2c/core/draws.h"
#include "c2c/core/error.h"
#include "c2c/neigh/knn_index.h"
#include "test_util.h"

namespace c2c {
namespace {

double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

TEST(Normals, SphereTenThousandPointsAccurateAndConsistentlyOutward) {
  std::mt19937_64 rng(11);
  const Eigen::Vector3d centre(3, -2, 5);
  const double radius = 2.5;
  std::vector<Eigen::Vector3d> pts(10000), truth(10000);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    truth[i] = test::random_unit(rng);
    pts[i] = centre + radius * truth[i];
  }
  const KnnIndex index(pts);
  const Neighborhoods g = knn_graph(pts, index, {.k = 16});
  auto normals = estimate_normals(pts, g);
  orient_normals_mst(pts, g, normals);
  double sum = 0;
  std::size_t inward = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double c = std::clamp(normals[i].dot(truth[i]), -1.0, 1.0);
    if (c < 0) ++inward;
    sum += degrees(std::acos(std::abs(c)));
    // Normalised: rounding only.
    EXPECT_NEAR(normals[i].norm(), 1.0, 1e-12);
  }
  // Noise-free, a PCA normal tilts by its neighbourhood centroid's offset over the radius (16
  // points within r ~0.2): ~0.5 degrees on average in a simulation, so 1 degree is twice that.
  EXPECT_LT(sum / pts.size(), 1.0);
  EXPECT_EQ(inward, 0u);  // consistent everywhere, and outward from the top
}

TEST(Normals, TwoSeparatePlanesEachConsistent) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 2000; ++i) {  // z = 0
    const auto [x, y] = draws<2>(u, rng);
    pts.emplace_back(x, y, 0.0);
  }
  for (int i = 0; i < 2000; ++i) {  // y = 0.3
    const auto [x, z] = draws<2>(u, rng);
    pts.emplace_back(x + 5, 0.3, z);
  }
  const KnnIndex index(pts);
  const Neighborhoods g = knn_graph(pts, index, {.k = 12});
  auto normals = estimate_normals(pts, g);
  orient_normals_mst(pts, g, normals);
  // Noise-free planes: the normals are exact up to rounding; 0.999 only tells the senses apart.
  for (int i = 1; i < 2000; ++i) EXPECT_GT(normals[i].dot(normals[0]), 0.999) << i;
  for (int i = 2001; i < 4000; ++i) EXPECT_GT(normals[i].dot(normals[2000]), 0.999) << i;
  EXPECT_GT(normals[0].z(), 0.999);  // a component's highest point faces +z
}

TEST(Normals, TowardViewpoint) {
  std::vector<Eigen::Vector3d> pts = {{0, 0, 0}, {1, 0, 0}};
  std::vector<Eigen::Vector3d> n = {{0, 0, 1}, {0, 0, -1}};
  orient_normals_toward(pts, Eigen::Vector3d(0, 0, -10), n);
  EXPECT_EQ(n[0], Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(n[1], Eigen::Vector3d(0, 0, -1));
}

TEST(Normals, SurfaceVariationSeparatesFlatFromEdge) {
  // Points on two faces of a box meeting at x = 0: flat inside a face, high along the edge.
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      pts.emplace_back(0.025 * i, 0.025 * j, 0.0);
      pts.emplace_back(0.0, 0.025 * j, 0.025 * (i + 1));
    }
  const KnnIndex index(pts);
  const Neighborhoods g = knn_graph(pts, index, {.k = 16});
  std::vector<float> variation;
  estimate_normals(pts, g, &variation);
  // Inside the floor all 16 neighbours lie in z = 0: rounding only. On the edge they split between
  // floor and wall: ~0.11 for this grid, so 0.02 is a fifth of it.
  EXPECT_LT(variation[2 * (20 * 40 + 20)], 1e-6);  // (0.5, 0.5, 0): inside the floor
  EXPECT_GT(variation[2 * (0 * 40 + 20)], 0.02);   // (0, 0.5, 0): on the edge
}

}  // namespace
}  // namespace c2c

namespace c2c {
namespace {

PointCloud noisy_hemisphere(std::size_t n) {
  PointCloud c;
  std::mt19937_64 rng(3);
  while (c.size() < n) {
    Eigen::Vector3d d = test::random_unit(rng);
    if (d.z() < 0.2) continue;
    c.positions.push_back(d);
  }
  return c;
}

TEST(ScanNormals, KeepsValidFileNormalsUnlessAskedToReestimate) {
  PointCloud c = noisy_hemisphere(2000);
  c.normals.assign(c.size(), Eigen::Vector3d(0, 0, 2));  // deliberately wrong but valid
  const KnnIndex index(c.positions);
  const Neighborhoods g = knn_graph(c.positions, index, {.k = 12});
  EXPECT_EQ(scan_normals(c, g)[7], Eigen::Vector3d(0, 0, 1));
  ScanNormalOptions opt;
  opt.reestimate = true;
  const auto fresh = scan_normals(c, g, opt);
  // Noise-free unit hemisphere, k = 12: a PCA normal is off by ~1 degree (2 at the rim); 0.99
  // allows 8, and a flipped normal gives -1. The same in RangeGridsFaceTheScanner.
  EXPECT_GT(fresh[7].dot(c.positions[7]), 0.99);
  c.normals[5] = Eigen::Vector3d::Zero();  // invalid: estimated instead
  EXPECT_GT(scan_normals(c, g)[7].dot(c.positions[7]), 0.99);
}

TEST(Normals, OnTheFlyQueriesMatchTheStoredGraph) {
  const PointCloud c = noisy_hemisphere(3000);
  const KnnIndex index(c.positions);
  const auto from_graph = estimate_normals(c.positions, knn_graph(c.positions, index, {.k = 20}));
  const auto on_the_fly = estimate_normals(c.positions, index, 20);
  ASSERT_EQ(from_graph.size(), on_the_fly.size());
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(from_graph[i], on_the_fly[i]) << i;
}

TEST(Normals, OnePassGivesTheGraphKnnGraphBuilds) {
  const PointCloud c = noisy_hemisphere(3000);
  const KnnIndex index(c.positions);
  for (bool symmetric : {false, true}) {
    const KnnGraphOptions options{.k = 8, .symmetric = symmetric};
    Neighborhoods graph;
    const auto normals = estimate_normals(c.positions, index, 20, {}, &graph, options);
    EXPECT_EQ(graph.ids, knn_graph(c.positions, index, options).ids);
    EXPECT_EQ(graph.offsets, knn_graph(c.positions, index, options).offsets);
    EXPECT_EQ(normals, estimate_normals(c.positions, index, 20));
  }
  Neighborhoods graph;
  EXPECT_THROW(estimate_normals(c.positions, index, 6, {}, &graph, {.k = 8}), Error);
}

TEST(ScanNormals, RangeGridsFaceTheScanner) {
  PointCloud c = noisy_hemisphere(2000);
  c.grid = GridShape{2000, 1, {}};
  for (int i = 0; i < 2000; ++i) c.grid->pixel.push_back(i);
  c.sensor_origin = Eigen::Vector3d(0, 0, 0);  // inside: every normal must point inward
  const KnnIndex index(c.positions);
  const Neighborhoods g = knn_graph(c.positions, index, {.k = 12});
  const auto n = scan_normals(c, g);
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_LT(n[i].dot(c.positions[i]), -0.99) << i;
}

}  // namespace
}  // namespace c2c
