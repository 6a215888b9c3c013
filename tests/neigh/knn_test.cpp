#include <gtest/gtest.h>

#include <algorithm>

#include "c2c/core/draws.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/neighborhoods.h"
#include "test_util.h"

namespace c2c {
namespace {

std::vector<Eigen::Vector3d> random_points(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> p(n);
  for (auto& x : p) x = draw_vector(u, rng).cwiseProduct(Eigen::Vector3d(1, 1, 0.1));
  return p;
}

std::vector<Neighbor> brute_force(const std::vector<Eigen::Vector3d>& p, const Eigen::Vector3d& q) {
  std::vector<Neighbor> all;
  for (std::size_t i = 0; i < p.size(); ++i)
    all.push_back({static_cast<PointId>(i), (p[i] - q).squaredNorm()});
  std::sort(all.begin(), all.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.squared_distance < b.squared_distance ||
           (a.squared_distance == b.squared_distance && a.id < b.id);
  });
  return all;
}

TEST(KnnIndex, MatchesBruteForce) {
  const auto pts = random_points(3000, 1);
  const KnnIndex index(pts);
  const auto queries = random_points(200, 2);
  for (const auto& q : queries) {
    const auto expect = brute_force(pts, q);
    const auto got = index.nearest(q, 16);
    ASSERT_EQ(got.size(), 16u);
    for (int j = 0; j < 16; ++j) {
      EXPECT_EQ(got[j].id, expect[j].id);
      EXPECT_DOUBLE_EQ(got[j].squared_distance, expect[j].squared_distance);
    }
    const double r = 0.08;
    const auto within = index.within(q, r);
    const auto n_expect = std::count_if(expect.begin(), expect.end(), [r](const Neighbor& x) {
      return x.squared_distance <= r * r;
    });
    ASSERT_EQ(static_cast<long>(within.size()), n_expect);
    for (std::size_t j = 0; j < within.size(); ++j) EXPECT_EQ(within[j].id, expect[j].id);
  }
}

// A thin slab with a dense cluster (crowded cells), coincident points (ties) and far outliers
// (points whose neighbours lie outside their block): every case all_nearest() hands to the tree.
std::vector<Eigen::Vector3d> mixed_points() {
  auto pts = random_points(6000, 7);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (int i = 0; i < 9000; ++i) pts.push_back(Eigen::Vector3d(0.5, 0.5, 0) + draw_vector(u, rng));
  for (int i = 0; i < 50; ++i) pts.push_back(pts[static_cast<std::size_t>(i) * 97]);
  for (int i = 0; i < 5; ++i) pts.push_back(Eigen::Vector3d(3.0 + i, -2.0, 1.5 * i));
  return pts;
}

TEST(KnnIndex, AllNearestGivesEachPointsNearestList) {
  const auto pts = mixed_points();
  const KnnIndex index(pts);
  for (int k : {1, 13, 65}) {
    std::vector<std::vector<Neighbor>> got(pts.size());
    std::vector<int> visits(pts.size(), 0);
    index.all_nearest(k, [&](std::size_t i, std::span<const Neighbor> nb) {
      got[i].assign(nb.begin(), nb.end());
      ++visits[i];  // each i once: no two calls write the same slot
    });
    for (std::size_t i = 0; i < pts.size(); ++i) {
      ASSERT_EQ(visits[i], 1) << i;
      const auto expect = index.nearest(pts[i], k);
      ASSERT_EQ(got[i].size(), expect.size()) << i;
      for (std::size_t j = 0; j < expect.size(); ++j) {
        EXPECT_EQ(got[i][j].id, expect[j].id) << "point " << i << " k " << k << " rank " << j;
        EXPECT_EQ(got[i][j].squared_distance, expect[j].squared_distance);
      }
    }
  }
}

TEST(KnnGraph, ExcludesSelfAndIsDeterministicAcrossRuns) {
  const auto pts = random_points(5000, 3);
  const KnnIndex index(pts);
  const Neighborhoods g = knn_graph(pts, index, {.k = 8});
  ASSERT_EQ(g.size(), pts.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    ASSERT_EQ(g.of(i).size(), 8u);
    for (PointId j : g.of(i)) EXPECT_NE(j, static_cast<PointId>(i));
    const auto expect = brute_force(pts, pts[i]);
    if (i % 500 == 0) {
      for (int j = 0; j < 8; ++j) EXPECT_EQ(g.of(i)[j], expect[j + 1].id);
    }
  }
  EXPECT_EQ(knn_graph(pts, index, {.k = 8}).ids, g.ids);
}

TEST(KnnGraph, SymmetricGraphHasEveryEdgeBothWays) {
  const auto pts = random_points(2000, 4);
  const KnnIndex index(pts);
  const Neighborhoods g = knn_graph(pts, index, {.k = 6, .symmetric = true});
  std::size_t edges = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto nb = g.of(i);
    EXPECT_TRUE(std::is_sorted(nb.begin(), nb.end()));
    EXPECT_GE(nb.size(), 6u);
    for (PointId j : nb) {
      const auto back = g.of(j);
      EXPECT_TRUE(std::binary_search(back.begin(), back.end(), static_cast<PointId>(i)));
      ++edges;
    }
  }
  EXPECT_EQ(edges, g.ids.size());
}

TEST(KnnGraph, CoincidentPointsStillExcludeSelf) {
  std::vector<Eigen::Vector3d> pts(10, Eigen::Vector3d::Zero());
  pts.push_back({1, 0, 0});
  const KnnIndex index(pts);
  const Neighborhoods g = knn_graph(pts, index, {.k = 3});
  ASSERT_EQ(g.size(), pts.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    ASSERT_EQ(g.of(i).size(), 3u);
    for (PointId j : g.of(i)) EXPECT_NE(j, static_cast<PointId>(i));
  }
}

TEST(MeshGraph, EdgesOfTriangles) {
  PointCloud c;
  c.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  c.triangles = {{0, 1, 2}, {0, 2, 3}};
  const Neighborhoods g = mesh_graph(c);
  EXPECT_EQ(std::vector<PointId>(g.of(0).begin(), g.of(0).end()), (std::vector<PointId>{1, 2, 3}));
  EXPECT_EQ(std::vector<PointId>(g.of(1).begin(), g.of(1).end()), (std::vector<PointId>{0, 2}));
}

}  // namespace
}  // namespace c2c
