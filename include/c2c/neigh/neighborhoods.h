// Neighborhoods: the adjacency graph of a scan in CSR form, built from the symmetric kNN graph,
// from scan-mesh triangles, or from the scanner's organised grid (broken at depth jumps).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "c2c/core/point_cloud.h"
#include "c2c/core/progress.h"

namespace c2c {

class KnnIndex;

struct Neighborhoods {
  std::vector<std::int64_t> offsets{0};  // size() + 1 entries
  std::vector<PointId> ids;              // neighbours of i: ids[offsets[i] .. offsets[i + 1])

  std::size_t size() const { return offsets.size() - 1; }
  std::span<const PointId> of(std::size_t i) const {
    return {ids.data() + offsets[i], static_cast<std::size_t>(offsets[i + 1] - offsets[i])};
  }
};

struct KnnGraphOptions {
  int k = 16;              // neighbours per point, the point itself excluded
  bool symmetric = false;  // add j -> i for every i -> j (an undirected graph)
};

// kNN lists in parallel (TBB); deterministic whatever the thread count. Throws c2c::Error(kInput)
// when the cloud has fewer than k + 1 points.
Neighborhoods knn_graph(const std::vector<Eigen::Vector3d>& points, const KnnIndex& index,
                        const KnnGraphOptions& options = {}, const ProgressFn& progress = {});

// Undirected graph of the triangles' edges.
Neighborhoods mesh_graph(const PointCloud& cloud);

struct GridGraphOptions {
  bool diagonals = true;  // 8-connected instead of 4-connected
  // An edge is broken where its length exceeds this many times the median grid-edge length
  // around it (a depth discontinuity: the two pixels see different surfaces).
  double jump_factor = 4.0;
};

// Undirected graph of grid pixels, for organised scans. Requires cloud.grid.
Neighborhoods grid_graph(const PointCloud& cloud, const GridGraphOptions& options = {});

// Makes every edge two-way, sorts each list and removes duplicates.
Neighborhoods symmetrize(const Neighborhoods& graph);

// A coarser graph over a subsample: every `stride`-th point by index (on points in spatial
// order, an even subsample), and a point of each connected component that none of them
// reaches. Each point belongs to the cell of the subsample point nearest it through the graph
// (breadth-first from all of them at once); two subsample points are adjacent when an edge
// joins their cells (so breaks in the graph, such as a range grid's depth jumps, stay breaks;
// and the coarse graph is undirected when the graph is).
struct CoarseGraph {
  std::vector<PointId> points;  // the subsample, by index into the fine points
  std::vector<PointId> cell;    // per fine point: its cell, an index into `points`
  Neighborhoods graph;          // over `points`, each list sorted
};
CoarseGraph coarsen(const Neighborhoods& graph, std::size_t stride);

}  // namespace c2c
