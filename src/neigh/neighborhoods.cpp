#include "c2c/neigh/neighborhoods.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "c2c/core/error.h"
#include "c2c/neigh/knn_index.h"

namespace c2c {

Neighborhoods knn_graph(const std::vector<Eigen::Vector3d>& points, const KnnIndex& index,
                        const KnnGraphOptions& options, const ProgressFn& progress) {
  const std::size_t n = points.size();
  const int k = options.k;
  if (k < 1) throw Error(ErrorCode::kUsage, "kNN graph: k must be at least 1");
  if (n < static_cast<std::size_t>(k) + 1)
    throw Error(ErrorCode::kInput, "kNN graph: needs at least " + std::to_string(k + 1) +
                                       " points for k = " + std::to_string(k) + ", the scan has " +
                                       std::to_string(n));
  Neighborhoods g;
  g.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i <= n; ++i) g.offsets[i] = static_cast<std::int64_t>(i) * k;
  g.ids.resize(n * k);
  index.all_nearest(
      k + 1,
      [&](std::size_t i, std::span<const Neighbor> nb) {
        // Drop the point itself (it may not come first when other points coincide with it), or
        // the farthest when it is not among them.
        PointId* out = g.ids.data() + i * k;
        int w = 0;
        for (const Neighbor& x : nb)
          if (x.id != static_cast<PointId>(i) && w < k) out[w++] = x.id;
      },
      "neighbours", progress);
  if (options.symmetric) return symmetrize(g);
  return g;  // (a conditional expression here would copy g)
}

Neighborhoods symmetrize(const Neighborhoods& graph) {
  const std::size_t n = graph.size();
  // The reversed edges: in[i] lists the points that have i as a neighbour, in increasing order.
  std::vector<std::int64_t> in_offsets(n + 1, 0);
  for (PointId j : graph.ids) ++in_offsets[static_cast<std::size_t>(j) + 1];
  for (std::size_t i = 0; i < n; ++i) in_offsets[i + 1] += in_offsets[i];
  std::vector<PointId> in(graph.ids.size());
  {
    std::vector<std::int64_t> fill(in_offsets.begin(), in_offsets.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      for (PointId j : graph.of(i)) in[fill[j]++] = static_cast<PointId>(i);
  }
  // Each list is the sorted union of both, without the point itself: counted, then written.
  auto merge = [&](std::size_t i, PointId* out) {
    thread_local std::vector<PointId> own;
    const auto row = graph.of(i);
    own.assign(row.begin(), row.end());
    std::sort(own.begin(), own.end());
    const PointId* a = own.data();
    const PointId* b = in.data() + in_offsets[i];
    const PointId* b_end = in.data() + in_offsets[i + 1];
    const PointId* a_end = a + row.size();
    std::size_t count = 0;
    PointId last = -1;
    while (a != a_end || b != b_end) {
      const PointId x = b == b_end || (a != a_end && *a < *b) ? *a++ : *b++;
      if (x == last || x == static_cast<PointId>(i)) continue;
      last = x;
      if (out) out[count] = x;
      ++count;
    }
    return count;
  };
  Neighborhoods out;
  out.offsets.assign(n + 1, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      out.offsets[i + 1] = static_cast<std::int64_t>(merge(i, nullptr));
  });
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.ids.resize(static_cast<std::size_t>(out.offsets[n]));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) merge(i, out.ids.data() + out.offsets[i]);
  });
  return out;
}

CoarseGraph coarsen(const Neighborhoods& graph, std::size_t stride) {
  const std::size_t n = graph.size();
  stride = std::max<std::size_t>(stride, 1);
  CoarseGraph out;
  out.cell.assign(n, -1);
  std::vector<PointId> queue;
  queue.reserve(n);
  const auto start = [&](std::size_t i) {
    out.cell[i] = static_cast<PointId>(out.points.size());
    out.points.push_back(static_cast<PointId>(i));
    queue.push_back(static_cast<PointId>(i));
  };
  for (std::size_t i = 0; i < n; i += stride) start(i);
  for (std::size_t h = 0, unreached = 0;;) {
    for (; h < queue.size(); ++h)
      for (PointId q : graph.of(queue[h]))
        if (out.cell[q] < 0) {
          out.cell[q] = out.cell[queue[h]];
          queue.push_back(q);
        }
    while (unreached < n && out.cell[unreached] >= 0) ++unreached;
    if (unreached == n) break;
    start(unreached);
  }
  // The cells' members, then each cell's adjacent cells (once each).
  const std::size_t m = out.points.size();
  std::vector<std::int64_t> first(m + 1, 0);
  for (PointId c : out.cell) ++first[static_cast<std::size_t>(c) + 1];
  for (std::size_t c = 0; c < m; ++c) first[c + 1] += first[c];
  std::vector<PointId> members(n);
  {
    std::vector<std::int64_t> fill(first.begin(), first.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members[fill[out.cell[i]]++] = static_cast<PointId>(i);
  }
  // Each cell's adjacent cells, sorted, in parallel (each thread marks the cells it has listed
  // for cell c with c).
  std::vector<std::vector<PointId>> lists(m);
  tbb::enumerable_thread_specific<std::vector<PointId>> marks(m, PointId(-1));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m, 1024), [&](const auto& r) {
    std::vector<PointId>& seen = marks.local();
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      for (std::int64_t k = first[c]; k < first[c + 1]; ++k)
        for (PointId q : graph.of(members[k])) {
          const PointId d = out.cell[q];
          if (d != static_cast<PointId>(c) && seen[d] != static_cast<PointId>(c)) {
            seen[d] = static_cast<PointId>(c);
            lists[c].push_back(d);
          }
        }
      std::sort(lists[c].begin(), lists[c].end());
    }
  });
  Neighborhoods& g = out.graph;
  g.offsets.assign(m + 1, 0);
  for (std::size_t c = 0; c < m; ++c)
    g.offsets[c + 1] = g.offsets[c] + static_cast<std::int64_t>(lists[c].size());
  g.ids.reserve(static_cast<std::size_t>(g.offsets[m]));
  for (const auto& l : lists) g.ids.insert(g.ids.end(), l.begin(), l.end());
  return out;
}

Neighborhoods mesh_graph(const PointCloud& cloud) {
  Neighborhoods g;
  g.offsets.assign(cloud.size() + 1, 0);
  // One directed edge per triangle side; symmetrize makes it undirected and unique.
  std::vector<std::int64_t> count(cloud.size() + 1, 0);
  for (const Triangle& t : cloud.triangles)
    for (int c = 0; c < 3; ++c) ++count[static_cast<std::size_t>(t[c]) + 1];
  for (std::size_t i = 0; i < cloud.size(); ++i) g.offsets[i + 1] = g.offsets[i] + count[i + 1];
  g.ids.resize(static_cast<std::size_t>(g.offsets.back()));
  std::vector<std::int64_t> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (const Triangle& t : cloud.triangles)
    for (int c = 0; c < 3; ++c) g.ids[fill[t[c]]++] = t[(c + 1) % 3];
  return symmetrize(g);
}

Neighborhoods grid_graph(const PointCloud& cloud, const GridGraphOptions& options) {
  if (!cloud.grid) throw Error(ErrorCode::kInput, "grid graph: the scan has no organised grid");
  const GridShape& grid = *cloud.grid;
  const std::size_t n = cloud.size();
  std::vector<PointId> at(static_cast<std::size_t>(grid.width) * grid.height, -1);
  for (std::size_t i = 0; i < n; ++i) at[grid.pixel[i]] = static_cast<PointId>(i);
  // Forward directions first (each edge is made once from them), then their opposites.
  static constexpr int kDx[] = {1, 0, 1, -1, -1, 0, -1, 1};
  static constexpr int kDy[] = {0, 1, 1, 1, 0, -1, -1, -1};
  const int forward = options.diagonals ? 4 : 2;
  auto neighbour = [&](PointId i, int d) -> PointId {
    const int x = grid.pixel[i] % grid.width + kDx[d], y = grid.pixel[i] / grid.width + kDy[d];
    if (x < 0 || x >= grid.width || y < 0 || y >= grid.height) return -1;
    return at[static_cast<std::size_t>(y) * grid.width + x];
  };
  auto step_length = [&](PointId i, PointId j, int d) {
    return (cloud.positions[i] - cloud.positions[j]).norm() /
           (kDx[d] && kDy[d] ? std::sqrt(2.0) : 1.0);
  };
  // Typical edge length around each point: the lower median of its edges' lengths per grid step.
  std::vector<float> typical(n, 0.f);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    float len[8];
    int m = 0;
    for (int d = 0; d < 8; ++d) {
      if (!options.diagonals && kDx[d] && kDy[d]) continue;
      const PointId j = neighbour(static_cast<PointId>(i), d);
      if (j >= 0) len[m++] = static_cast<float>(step_length(static_cast<PointId>(i), j, d));
    }
    for (int a = 1; a < m; ++a)  // insertion sort of at most eight lengths
      for (int b = a; b > 0 && len[b] < len[b - 1]; --b) std::swap(len[b], len[b - 1]);
    typical[i] = m ? len[(m - 1) / 2] : 0.f;
  });
  Neighborhoods directed;
  directed.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < forward; ++d) {
      const PointId j = neighbour(static_cast<PointId>(i), d);
      if (j < 0) continue;
      const double ref = std::min(typical[i], typical[j]);
      if (step_length(static_cast<PointId>(i), j, d) <= options.jump_factor * ref)
        directed.ids.push_back(j);
    }
    directed.offsets[i + 1] = static_cast<std::int64_t>(directed.ids.size());
  }
  return symmetrize(directed);
}

}  // namespace c2c
