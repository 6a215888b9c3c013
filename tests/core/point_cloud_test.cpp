// PointCloud helpers: the Z-order and the permuted copy that the pipeline runs on.
#include "c2c/core/point_cloud.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "c2c/core/error.h"

namespace c2c {
namespace {

TEST(SpatialOrder, IsAPermutationThatKeepsNeighboursNear) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3d> pts(20000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  const std::vector<PointId> order = spatial_order(pts);
  std::vector<PointId> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], static_cast<PointId>(i));
  // Consecutive points are close in Z-order (random order: about 0.66 apart on average).
  double step = 0;
  for (std::size_t k = 1; k < order.size(); ++k) step += (pts[order[k]] - pts[order[k - 1]]).norm();
  // 20,000 points in the unit cube are ~0.04 apart (n^(-1/3)); Z-order steps ~0.05 on average
  // (a simulation), so 0.1 sits between that and the random order's 0.66.
  EXPECT_LT(step / double(order.size() - 1), 0.1);
  EXPECT_EQ(spatial_order(pts), order);  // deterministic
  // A cube's eight octants come one after another: the first tenth lies in one octant.
  // The first octant holds ~2,500 points (sd ~50), more than the 2,000 checked; it ends at the
  // box's midpoint, within ~1e-4 of 0.5 as the extreme points lie that near the cube's faces.
  for (std::size_t k = 0; k < order.size() / 10; ++k) EXPECT_LT(pts[order[k]].maxCoeff(), 0.501);
}

TEST(Permuted, CarriesEverythingOfEachPoint) {
  PointCloud c;
  for (int i = 0; i < 4; ++i) {
    c.positions.push_back({double(i), 0, 0});
    c.normals.push_back({0, 0, double(i + 1)});
    c.colors.push_back({std::uint8_t(i), 0, 0});
    c.intensities.push_back(float(i));
  }
  c.attributes["label"] = {10, 11, 12, 13};
  c.grid = GridShape{2, 2, {0, 1, 2, 3}};
  c.triangles = {{0, 1, 2}, {1, 3, 2}};
  c.sensor_origin = Eigen::Vector3d(1, 2, 3);
  const std::vector<PointId> order = {2, 0, 3, 1};
  const PointCloud p = permuted(c, order);
  p.check_consistent();
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto i = static_cast<std::size_t>(order[k]);
    EXPECT_EQ(p.positions[k], c.positions[i]);
    EXPECT_EQ(p.normals[k], c.normals[i]);
    EXPECT_EQ(p.colors[k], c.colors[i]);
    EXPECT_EQ(p.intensities[k], c.intensities[i]);
    EXPECT_EQ(p.attributes.at("label")[k], c.attributes.at("label")[i]);
    EXPECT_EQ(p.grid->pixel[k], c.grid->pixel[i]);
  }
  // The same triangles, corner for corner, in the new numbering.
  ASSERT_EQ(p.triangles.size(), c.triangles.size());
  for (std::size_t t = 0; t < c.triangles.size(); ++t)
    for (int corner = 0; corner < 3; ++corner)
      EXPECT_EQ(p.positions[p.triangles[t][corner]], c.positions[c.triangles[t][corner]]);
  EXPECT_EQ(p.sensor_origin, c.sensor_origin);
  EXPECT_THROW(permuted(c, std::vector<PointId>{0, 1, 1, 3}), Error);
  EXPECT_THROW(permuted(c, std::vector<PointId>{0, 1, 2}), Error);
}

}  // namespace
}  // namespace c2c
