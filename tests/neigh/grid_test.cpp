#include <gtest/gtest.h>

#include <algorithm>

#include "c2c/neigh/grid_mesh.h"
#include "c2c/neigh/neighborhoods.h"

namespace c2c {
namespace {

// A 6 x 4 range image of two planes at depths 1 and 3 (columns 0-2 and 3-5): a depth jump.
PointCloud step_scene() {
  PointCloud c;
  c.grid = GridShape{6, 4, {}};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x) {
      if (x == 1 && y == 1) continue;  // a missing return
      const double z = x < 3 ? 1.0 : 3.0;
      c.positions.emplace_back(0.01 * x * z, 0.01 * y * z, z);
      c.grid->pixel.push_back(y * 6 + x);
    }
  return c;
}

bool linked(const Neighborhoods& g, PointId a, PointId b) {
  const auto nb = g.of(a);
  return std::binary_search(nb.begin(), nb.end(), b);
}

TEST(GridGraph, ConnectsPixelsAndBreaksAtDepthJumps) {
  const PointCloud c = step_scene();
  const Neighborhoods g = grid_graph(c);
  auto id = [&](int x, int y) {
    const auto it = std::find(c.grid->pixel.begin(), c.grid->pixel.end(), y * 6 + x);
    return static_cast<PointId>(it - c.grid->pixel.begin());
  };
  EXPECT_TRUE(linked(g, id(0, 0), id(1, 0)));
  EXPECT_TRUE(linked(g, id(0, 0), id(0, 1)));
  EXPECT_TRUE(linked(g, id(4, 2), id(5, 3)));   // diagonal
  EXPECT_TRUE(linked(g, id(5, 3), id(4, 2)));   // and back
  EXPECT_FALSE(linked(g, id(2, 0), id(3, 0)));  // across the depth jump
  EXPECT_FALSE(linked(g, id(2, 2), id(3, 3)));
  const Neighborhoods four = grid_graph(c, {.diagonals = false});
  EXPECT_FALSE(linked(four, id(4, 2), id(5, 3)));
}

TEST(GridMesh, TrianglesNeverSpanJumpsOrHoles) {
  const PointCloud c = step_scene();
  const Neighborhoods g = grid_graph(c);
  const auto tris = triangulate_grid(c, g);
  // Right plane: 2 x 3 cells, 2 triangles each.
  std::size_t right = 0;
  for (const Triangle& t : tris) {
    const double z0 = c.positions[t[0]].z();
    for (PointId v : t) EXPECT_EQ(c.positions[v].z(), z0);
    if (z0 == 3.0) ++right;
  }
  EXPECT_EQ(right, 12u);
  // Left: the 2 full cells give 2 triangles each, the 4 cells around the hole 1 each.
  EXPECT_EQ(tris.size(), 12u + 8u);
}

}  // namespace
}  // namespace c2c
