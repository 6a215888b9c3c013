#include "c2c/neigh/neighborhoods.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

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
  std::atomic<std::size_t> done{0};
  const auto order = index.spatial_order();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
    std::vector<Neighbor> nb;
    for (std::size_t s = r.begin(); s != r.end(); ++s) {
      const std::size_t i = order[s];
      index.nearest(points[i], k + 1, nb);
      // Drop the point itself (it may not come first when other points coincide with it).
      auto self = std::find_if(nb.begin(), nb.end(),
                               [i](const Neighbor& x) { return x.id == static_cast<PointId>(i); });
      if (self != nb.end()) nb.erase(self);
      else nb.pop_back();
      PointId* out = g.ids.data() + i * k;
      for (int j = 0; j < k; ++j) out[j] = nb[j].id;
    }
    const std::size_t d = done.fetch_add(r.size()) + r.size();
    if (progress && (d * 20 / n) != ((d - r.size()) * 20 / n)) progress("neighbours", double(d) / n);
  });
  if (options.symmetric) return symmetrize(g);
  return g;  // (a conditional expression here would copy g)
}

Neighborhoods symmetrize(const Neighborhoods& graph) {
  const std::size_t n = graph.size();
  std::vector<std::int64_t> count(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (PointId j : graph.of(i)) {
      ++count[i + 1];
      ++count[static_cast<std::size_t>(j) + 1];
    }
  Neighborhoods out;
  out.offsets.assign(n + 1, 0);
  out.offsets[0] = 0;
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] = out.offsets[i] + count[i + 1];
  out.ids.resize(static_cast<std::size_t>(out.offsets[n]));
  std::vector<std::int64_t> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (PointId j : graph.of(i)) {
      out.ids[fill[i]++] = j;
      out.ids[fill[j]++] = static_cast<PointId>(i);
    }
  // Sort and deduplicate each list, compacting in place.
  std::int64_t w = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t b = out.offsets[i], e = out.offsets[i + 1];
    std::sort(out.ids.begin() + b, out.ids.begin() + e);
    const std::int64_t start = w;
    for (std::int64_t r = b; r < e; ++r)
      if (r == b || out.ids[r] != out.ids[r - 1])
        if (out.ids[r] != static_cast<PointId>(i)) out.ids[w++] = out.ids[r];
    out.offsets[i] = start;
  }
  out.offsets[n] = w;
  out.ids.resize(static_cast<std::size_t>(w));
  out.ids.shrink_to_fit();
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
    return (cloud.positions[i] - cloud.positions[j]).norm() / (kDx[d] && kDy[d] ? std::sqrt(2.0) : 1.0);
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
