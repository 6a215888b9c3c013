#include "c2c/neigh/grid_mesh.h"

#include <algorithm>

namespace c2c {

std::vector<Triangle> triangulate_grid(const PointCloud& cloud, const Neighborhoods& grid_edges) {
  std::vector<Triangle> tris;
  if (!cloud.grid) return tris;
  const GridShape& g = *cloud.grid;
  std::vector<PointId> at(static_cast<std::size_t>(g.width) * g.height, -1);
  for (std::size_t i = 0; i < cloud.size(); ++i) at[g.pixel[i]] = static_cast<PointId>(i);
  auto linked = [&](PointId a, PointId b) {
    if (a < 0 || b < 0) return false;
    const auto nb = grid_edges.of(a);
    return std::binary_search(nb.begin(), nb.end(), b);
  };
  auto add = [&](PointId a, PointId b, PointId c) {
    if (linked(a, b) && linked(b, c) && linked(c, a)) tris.push_back({a, b, c});
  };
  for (int y = 0; y + 1 < g.height; ++y)
    for (int x = 0; x + 1 < g.width; ++x) {
      const std::size_t base = static_cast<std::size_t>(y) * g.width + x;
      const PointId p00 = at[base], p10 = at[base + 1], p01 = at[base + g.width],
                    p11 = at[base + g.width + 1];
      // Split along the shorter diagonal when all four corners are there.
      const bool main_diag = p00 >= 0 && p11 >= 0 &&
                             (p10 < 0 || p01 < 0 ||
                              (cloud.positions[p00] - cloud.positions[p11]).squaredNorm() <=
                                  (cloud.positions[p10] - cloud.positions[p01]).squaredNorm());
      if (main_diag) {
        add(p00, p10, p11);
        add(p00, p11, p01);
      } else {
        add(p00, p10, p01);
        add(p10, p11, p01);
      }
    }
  return tris;
}

}  // namespace c2c
