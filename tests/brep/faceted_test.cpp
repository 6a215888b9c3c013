#include "c2c/brep/faceted.h"

#include <gtest/gtest.h>

#include "c2c/core/error.h"
#include "c2c/export/write_shape.h"
#include "c2c/neigh/grid_mesh.h"
#include "cube_mesh.h"
#include "test_util.h"

namespace c2c {
namespace {

TEST(Faceted, ClosedMeshBecomesSolidWithItsVolume) {
  const FacetedResult r = build_faceted(test::cube_mesh());
  EXPECT_TRUE(r.solid);
  EXPECT_EQ(r.faces, 12u);
  const ShapeSummary s = r.shape.summary();
  EXPECT_TRUE(s.valid);
  EXPECT_TRUE(s.closed);
  EXPECT_EQ(s.solids, 1);
  // One face per triangle; 12 triangles of 3 edges, each shared by two: 18 edges.
  EXPECT_EQ(s.faces, 12);
  EXPECT_EQ(s.edges, 18);
  EXPECT_EQ(s.vertices, 8);
  // 2 x 3 x 4 and its faces' areas, exact for plane faces: 1e-9 is rounding.
  EXPECT_NEAR(s.volume, 24.0, 1e-9);
  EXPECT_NEAR(s.area, 2 * (6 + 8 + 12), 1e-9);
}

TEST(Faceted, InwardMeshIsTurnedOutward) {
  PointCloud c = test::cube_mesh();
  for (Triangle& t : c.triangles) std::swap(t[1], t[2]);
  const FacetedResult r = build_faceted(c);
  ASSERT_TRUE(r.solid);
  // Exact up to rounding, as above; an inward shell would give -24.
  EXPECT_NEAR(r.shape.summary().volume, 24.0, 1e-9);
}

TEST(Faceted, OpenMeshIsAShell) {
  PointCloud c = test::cube_mesh();
  c.triangles.pop_back();
  const FacetedResult r = build_faceted(c);
  EXPECT_FALSE(r.solid);
  const ShapeSummary s = r.shape.summary();
  EXPECT_EQ(s.faces, 11);
  EXPECT_EQ(s.solids, 0);
  EXPECT_FALSE(s.closed);
}

TEST(Faceted, DegenerateTrianglesAreSkippedAndCounted) {
  PointCloud c = test::cube_mesh();
  c.positions.emplace_back(1.0, 0.0, 0.0);  // on the edge 0-1: a zero-area triangle with 0 and 1
  c.triangles.push_back({0, 8, 1});
  const FacetedResult r = build_faceted(c);
  EXPECT_EQ(r.skipped_degenerate, 1u);
  EXPECT_EQ(r.faces, 12u);
}

TEST(Faceted, BareCloudIsRejected) {
  PointCloud c;
  c.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(build_faceted(c), Error);
}

TEST(Faceted, GridTriangulationToShellRoundTripsThroughStep) {
  test::TempDir dir;
  PointCloud c;
  c.grid = GridShape{20, 15, {}};
  for (int y = 0; y < 15; ++y)
    for (int x = 0; x < 20; ++x) {
      c.positions.emplace_back(0.1 * x, 0.1 * y, 0.01 * std::sin(x + y));
      c.grid->pixel.push_back(y * 20 + x);
    }
  c.triangles = triangulate_grid(c, grid_graph(c));
  ASSERT_EQ(c.triangles.size(), 19u * 14u * 2u);
  const FacetedResult r = build_faceted(c);
  write_shape(dir / "grid.step", r.shape);
  EXPECT_EQ(read_cad(dir / "grid.step").summary().faces, static_cast<int>(c.triangles.size()));
}

}  // namespace
}  // namespace c2c
