// Triangulation of an organised range grid: two triangles per grid cell whose corners are
// returns joined by unbroken grid edges (no triangle spans a depth discontinuity).
#pragma once

#include <vector>

#include "c2c/core/point_cloud.h"
#include "c2c/neigh/neighborhoods.h"

namespace c2c {

// `grid_edges` is grid_graph(cloud). The diagonal of each cell is its shorter one.
std::vector<Triangle> triangulate_grid(const PointCloud& cloud, const Neighborhoods& grid_edges);

}  // namespace c2c
