#include "c2c/neigh/normals.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <numeric>

#include "c2c/core/draws.h"
#include "c2c/core/error.h"
#include "c2c/neigh/free_space.h"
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

// A table sampled at spacing 1 (120 x 120) with a tall box (10 x 10 x 30) standing on it, its top
// and four sides; each point's outward normal in `truth`.
void table_with_a_tall_box(std::vector<Eigen::Vector3d>& pts, std::vector<Eigen::Vector3d>& truth) {
  for (int x = -60; x < 60; ++x)
    for (int y = -60; y < 60; ++y)
      if (std::abs(x + 0.5) > 5 || std::abs(y + 0.5) > 5) {
        pts.emplace_back(x + 0.5, y + 0.5, 0);
        truth.emplace_back(0, 0, 1);
      }
  for (int a = -5; a < 5; ++a)
    for (int b = -5; b < 5; ++b) {
      pts.emplace_back(a + 0.5, b + 0.5, 30);
      truth.emplace_back(0, 0, 1);
    }
  for (int s = 0; s < 4; ++s) {
    const Eigen::Vector3d out =
        Eigen::AngleAxisd(s * std::numbers::pi / 2, Eigen::Vector3d::UnitZ()) *
        Eigen::Vector3d::UnitX();
    const Eigen::Vector3d along = Eigen::Vector3d::UnitZ().cross(out);
    for (int a = -5; a < 5; ++a)
      for (int z = 0; z < 30; ++z) {
        pts.push_back(5 * out + (a + 0.5) * along + Eigen::Vector3d(0, 0, z + 0.5));
        truth.push_back(out);
      }
  }
}

TEST(Normals, OutwardFromWhereTheScannerCanHaveStoodNotFromTheCentroid) {
  // The table's points far outnumber the box's and the centroid lies above the table, so "away
  // from the centroid" turns the table's normals down; rays along the box's normals say which
  // side is open (its top's rays down meet the table, its sides' rays in meet the far side).
  std::vector<Eigen::Vector3d> pts, truth;
  table_with_a_tall_box(pts, truth);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  c /= double(pts.size());
  const KnnIndex index(pts);
  const Neighborhoods g = knn_graph(pts, index, {.k = 12});
  auto normals = estimate_normals(pts, g);
  orient_normals_mst(pts, g, normals);
  double away = 0;  // what the centroid rule would decide from
  for (std::size_t i = 0; i < pts.size(); ++i) away += normals[i].dot(pts[i] - c);
  ASSERT_LT(away, 0) << "the test no longer shows the centroid rule failing";
  orient_normals_outward(pts, g, FreeSpace(pts, 2.0), normals);
  std::size_t out = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) out += normals[i].dot(truth[i]) > 0;
  EXPECT_GT(double(out) / double(pts.size()), 0.99);
}

TEST(FreeSpace, RaysTellAClosedSurfacesOutsideNotASheets) {
  std::mt19937_64 rng(5);
  std::vector<Eigen::Vector3d> sphere(20000), out(20000);
  for (std::size_t i = 0; i < sphere.size(); ++i) sphere[i] = out[i] = test::random_unit(rng);
  std::vector<PointId> all(sphere.size());
  std::iota(all.begin(), all.end(), PointId(0));
  const FreeSpace closed(sphere, 0.1);
  EXPECT_EQ(closed.sense(sphere, out, all, kFaceSenseShare), 1);
  for (auto& n : out) n = -n;
  EXPECT_EQ(closed.sense(sphere, out, all, kFaceSenseShare), -1);
  EXPECT_FALSE(closed.escapes(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
  std::vector<Eigen::Vector3d> sheet, up;
  for (int x = 0; x < 50; ++x)
    for (int y = 0; y < 50; ++y) sheet.emplace_back(x, y, 0), up.emplace_back(0, 0, 1);
  std::vector<PointId> ids(sheet.size());
  std::iota(ids.begin(), ids.end(), PointId(0));
  EXPECT_EQ(FreeSpace(sheet, 2.0).sense(sheet, up, ids, kFaceSenseShare), 0);
}

TEST(FreeSpace, ARayCrossesASurfaceButPassesOneItRunsAlong) {
  // A floor (50 x 50 at z = 0), a small roof over one corner (10 x 10 at z = 10) and a wall
  // (x = 30, 0 < z <= 20), spacing 1, cells of 2.
  std::vector<Eigen::Vector3d> pts;
  for (int x = 0; x < 50; ++x)
    for (int y = 0; y < 50; ++y) pts.emplace_back(x, y, 0);
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y) pts.emplace_back(x, y, 10);
  for (int y = 0; y < 50; ++y)
    for (int z = 1; z <= 20; ++z) pts.emplace_back(30, y, z);
  const FreeSpace space(pts, 2.0);
  const Eigen::Vector3d up(0, 0, 1);
  EXPECT_FALSE(space.escapes(Eigen::Vector3d(5, 5, 0), up));     // under the roof
  EXPECT_TRUE(space.escapes(Eigen::Vector3d(40, 40, 0), up));    // in the open
  EXPECT_TRUE(space.escapes(Eigen::Vector3d(30.5, 20, 0), up));  // up along the wall
  EXPECT_FALSE(space.escapes(Eigen::Vector3d(40, 20, 5), Eigen::Vector3d(-1, 0, 0)));  // into it
}

TEST(Normals, FixedPointsKeepTheirSenseAndTheRestFollow) {
  // Two planes apart, all normals down; one point of the first is fixed up. The first plane
  // turns up from it; the second, with nothing fixed, keeps its sense (down), where without a
  // fixed point at all each plane turns to +z.
  std::vector<Eigen::Vector3d> pts, normals;
  for (int x = 0; x < 20; ++x)
    for (int y = 0; y < 20; ++y) {
      pts.emplace_back(x, y, 0);
      pts.emplace_back(x + 100, y, 5);
    }
  normals.assign(pts.size(), Eigen::Vector3d(0, 0, -1));
  const KnnIndex index(pts);
  const Neighborhoods g = knn_graph(pts, index, {.k = 8});
  std::vector<char> fixed(pts.size(), 0);
  normals[0] = Eigen::Vector3d(0, 0, 1);
  fixed[0] = 1;
  orient_normals_mst(pts, g, normals, {}, &fixed);
  for (std::size_t i = 0; i < pts.size(); ++i)
    EXPECT_EQ(normals[i].z(), pts[i].x() < 50 ? 1.0 : -1.0) << i;
  std::vector<Eigen::Vector3d> free = normals;
  orient_normals_mst(pts, g, free);
  for (const auto& n : free) EXPECT_EQ(n.z(), 1.0);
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
