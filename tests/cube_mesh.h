// A closed box mesh 2 x 3 x 4 (volume 24: 12 triangles, 18 edges) with outward triangles, for the
// faceted and the CAD-writing tests.
#pragma once
#include "c2c/core/point_cloud.h"

namespace c2c::test {

inline PointCloud cube_mesh() {
  PointCloud c;
  for (int i = 0; i < 8; ++i)
    c.positions.emplace_back(2.0 * (i & 1), 3.0 * ((i >> 1) & 1), 4.0 * (i >> 2));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    c.triangles.push_back({q[0], q[1], q[2]});
    c.triangles.push_back({q[0], q[2], q[3]});
  }
  return c;
}

}  // namespace c2c::test
