#include "c2c/neigh/normals.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <limits>
#include <numbers>

#include "c2c/core/error.h"
#include "c2c/neigh/knn_index.h"

namespace c2c {

namespace {

// The median length of the graph's edges from an even sample of 1000 to 2000 points.
double median_edge(const std::vector<Eigen::Vector3d>& points, const Neighborhoods& graph) {
  const std::size_t step = std::max<std::size_t>(1, points.size() / 1000);
  std::vector<double> d;
  for (std::size_t i = 0; i < points.size(); i += step)
    for (PointId j : graph.of(i)) d.push_back((points[j] - points[i]).norm());
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

// PCA normal (and surface variation) of point i from its neighbours.
void pca_normal(const std::vector<Eigen::Vector3d>& points, std::size_t i,
                std::span<const PointId> nb, Eigen::Vector3d& normal, float* variation) {
  const Eigen::Vector3d& p0 = points[i];
  // Covariance about the mean, accumulated relative to p0 for numerical safety.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
  for (PointId j : nb) {
    const Eigen::Vector3d d = points[j] - p0;
    sum += d;
    sq.noalias() += d * d.transpose();
  }
  const double m = static_cast<double>(nb.size()) + 1.0;  // p0 contributes a zero vector
  const Eigen::Vector3d mean = sum / m;
  const Eigen::Matrix3d cov = sq / m - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  Eigen::Vector3d nrm = es.eigenvectors().col(0);
  if (!nrm.allFinite() || nrm.squaredNorm() < 0.5) {
    es.compute(cov);  // the iterative solver copes with (near) repeated eigenvalues
    nrm = es.eigenvectors().col(0);
  }
  normal = nrm.normalized();
  if (variation) {
    const Eigen::Vector3d ev = es.eigenvalues().cwiseMax(0.0);
    const double total = ev.sum();
    *variation = total > 0 ? static_cast<float>(ev[0] / total) : 0.f;
  }
}

}  // namespace

std::vector<Eigen::Vector3d> estimate_normals(const std::vector<Eigen::Vector3d>& points,
                                              const Neighborhoods& graph,
                                              std::vector<float>* variation,
                                              const ProgressFn& progress) {
  const std::size_t n = points.size();
  if (graph.size() != n)
    throw Error(ErrorCode::kInternal, "normals: graph and points differ in size");
  std::vector<Eigen::Vector3d> normals(n);
  if (variation) variation->assign(n, 0.f);
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      pca_normal(points, i, graph.of(i), normals[i], variation ? &(*variation)[i] : nullptr);
    const std::size_t d = done.fetch_add(r.size()) + r.size();
    if (progress && (d * 20 / n) != ((d - r.size()) * 20 / n)) progress("normals", double(d) / n);
  });
  return normals;
}

std::vector<Eigen::Vector3d> estimate_normals(const std::vector<Eigen::Vector3d>& points,
                                              const KnnIndex& index, int k,
                                              const ProgressFn& progress, Neighborhoods* graph,
                                              const KnnGraphOptions& graph_options) {
  if (points.size() < static_cast<std::size_t>(k) + 1)
    throw Error(ErrorCode::kInput, "normals: need at least " + std::to_string(k + 1) +
                                       " points for k = " + std::to_string(k));
  const std::size_t gk = graph ? static_cast<std::size_t>(graph_options.k) : 0;
  if (gk > static_cast<std::size_t>(k) || (graph && gk < 1))
    throw Error(ErrorCode::kUsage, "normals: the graph's k must be between 1 and the normals' k");
  if (graph) {
    graph->offsets.resize(points.size() + 1);
    for (std::size_t i = 0; i <= points.size(); ++i)
      graph->offsets[i] = static_cast<std::int64_t>(i * gk);
    graph->ids.resize(points.size() * gk);
  }
  std::vector<Eigen::Vector3d> normals(points.size());
  index.all_nearest(
      k + 1,
      [&](std::size_t i, std::span<const Neighbor> nb) {
        // Without the point itself, or without the farthest when it is not among them.
        thread_local std::vector<PointId> ids;
        ids.clear();
        for (const Neighbor& x : nb)
          if (x.id != static_cast<PointId>(i) && ids.size() < static_cast<std::size_t>(k))
            ids.push_back(x.id);
        // The graph takes the nearest gk of the same list, as knn_graph() would.
        if (gk)
          std::copy_n(ids.begin(), gk, graph->ids.begin() + static_cast<std::ptrdiff_t>(i * gk));
        pca_normal(points, i, ids, normals[i], nullptr);
      },
      "normals", progress);
  if (graph && graph_options.symmetric) *graph = symmetrize(*graph);
  return normals;
}

namespace {

// A binary min-heap over point ids keyed by float, with decrease-key (Prim's algorithm).
class IndexedHeap {
 public:
  explicit IndexedHeap(std::size_t n) : pos_(n, -1) {}
  bool empty() const { return heap_.empty(); }
  bool contains(PointId v) const { return pos_[v] >= 0; }
  void push_or_decrease(PointId v, float key) {
    if (pos_[v] < 0) {
      pos_[v] = static_cast<std::int32_t>(heap_.size());
      heap_.push_back({key, v});
      up(heap_.size() - 1);
    } else if (key < heap_[pos_[v]].key) {
      heap_[pos_[v]].key = key;
      up(static_cast<std::size_t>(pos_[v]));
    }
  }
  PointId pop() {
    const PointId top = heap_.front().id;
    pos_[top] = -1;
    if (heap_.size() > 1) {
      heap_.front() = heap_.back();
      pos_[heap_.front().id] = 0;
      heap_.pop_back();
      down(0);
    } else {
      heap_.pop_back();
    }
    return top;
  }

 private:
  struct Entry {
    float key;
    PointId id;
  };
  static bool less(const Entry& a, const Entry& b) {
    return a.key < b.key || (a.key == b.key && a.id < b.id);
  }
  void place(std::size_t i) { pos_[heap_[i].id] = static_cast<std::int32_t>(i); }
  void up(std::size_t i) {
    while (i > 0) {
      const std::size_t p = (i - 1) / 2;
      if (!less(heap_[i], heap_[p])) break;
      std::swap(heap_[i], heap_[p]);
      place(i);
      place(p);
      i = p;
    }
  }
  void down(std::size_t i) {
    for (;;) {
      std::size_t best = i;
      const std::size_t l = 2 * i + 1, r = l + 1;
      if (l < heap_.size() && less(heap_[l], heap_[best])) best = l;
      if (r < heap_.size() && less(heap_[r], heap_[best])) best = r;
      if (best == i) return;
      std::swap(heap_[i], heap_[best]);
      place(i);
      place(best);
      i = best;
    }
  }
  std::vector<Entry> heap_;
  std::vector<std::int32_t> pos_;
};

}  // namespace

void orient_normals_mst(const std::vector<Eigen::Vector3d>& points, const Neighborhoods& graph,
                        std::vector<Eigen::Vector3d>& normals, const ProgressFn& progress,
                        const std::vector<char>* fixed) {
  const std::size_t n = points.size();
  if (graph.size() != n || normals.size() != n || (fixed && fixed->size() != n))
    throw Error(ErrorCode::kInternal, "orient normals: graph, points and normals differ in size");
  // key[i]: weight of the best tree edge reaching i so far; negative once i is in the tree.
  // A point's normal is flipped to agree with the tree neighbour that offers the best edge as
  // soon as it is offered, so when the point is popped it agrees with its final parent.
  std::vector<float> key(n, std::numeric_limits<float>::infinity());
  auto done = [&key](PointId i) { return key[i] < 0; };
  IndexedHeap heap(n);
  std::size_t visited = 0;
  auto grow = [&] {
    while (!heap.empty()) {
      const PointId v = heap.pop();
      key[v] = -1.f;
      if (progress && ++visited % (n / 20 + 1) == 0) progress("orientation", double(visited) / n);
      for (PointId j : graph.of(v)) {
        if (done(j) || (fixed && (*fixed)[j])) continue;
        const double dot = normals[v].dot(normals[j]);
        const float w = static_cast<float>(std::max(0.0, 1.0 - std::abs(dot)));
        if (w < key[j]) {
          key[j] = w;
          if (dot < 0) normals[j] = -normals[j];
          heap.push_or_decrease(j, w);
        }
      }
    }
  };
  // The fixed points are roots of one tree together.
  if (fixed) {
    for (std::size_t i = 0; i < n; ++i)
      if ((*fixed)[i]) key[i] = 0.f, heap.push_or_decrease(static_cast<PointId>(i), 0.f);
    grow();
  }
  // Then roots in order of decreasing z, so every component starts at its highest point. Points
  // are visited once; a point first reached as a root whose own neighbours are already oriented
  // (reachable only against the direction of a kNN edge) takes their orientation instead.
  std::vector<PointId> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<PointId>(i);
  std::sort(order.begin(), order.end(), [&](PointId a, PointId b) {
    return points[a].z() > points[b].z() || (points[a].z() == points[b].z() && a < b);
  });
  for (PointId root : order) {
    if (done(root)) continue;
    // Orient the root from its best-aligned oriented neighbour, or to +z (with `fixed`: it keeps
    // its sense, that of an earlier orientation).
    PointId best = -1;
    double best_dot = -1;
    for (PointId j : graph.of(root))
      if (done(j) && std::abs(normals[j].dot(normals[root])) > best_dot) {
        best = j;
        best_dot = std::abs(normals[j].dot(normals[root]));
      }
    if (best >= 0 ? normals[best].dot(normals[root]) < 0 : !fixed && normals[root].z() < 0)
      normals[root] = -normals[root];
    heap.push_or_decrease(root, 0.f);
    grow();
  }
}

void orient_normals_outward(const std::vector<Eigen::Vector3d>& points, const Neighborhoods& graph,
                            const FreeSpace& free, std::vector<Eigen::Vector3d>& normals,
                            const ProgressFn& progress) {
  orient_normals_mst(points, graph, normals, progress);
  if (points.empty()) return;
  // Of the whole scan (an even sample of 1000 to 2000 points), the rays of the things on a table
  // decide, diluted by the table's.
  std::vector<PointId> sample;
  const std::size_t stride = std::max<std::size_t>(1, points.size() / 1000);
  for (std::size_t i = 0; i < points.size(); i += stride) sample.push_back(static_cast<PointId>(i));
  int sense = free.sense(points, normals, sample, 0.02, sample.size());
  if (sense == 0) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : points) c += p;
    c /= static_cast<double>(points.size());
    double out = 0;
    for (std::size_t i = 0; i < points.size(); ++i) out += normals[i].dot(points[i] - c);
    sense = out < 0 ? -1 : 1;
  }
  if (sense < 0)
    for (Eigen::Vector3d& v : normals) v = -v;
}

int normal_neighbours(const ScanStats& stats) {
  if (!(stats.spacing > 0)) return 12;
  const double r = 4 * stats.noise / stats.spacing;
  return static_cast<int>(std::clamp(std::numbers::pi * r * r, 12.0, 64.0));
}

std::vector<Eigen::Vector3d> scan_normals(const PointCloud& cloud, const Neighborhoods& graph,
                                          const ScanNormalOptions& options,
                                          const ProgressFn& progress) {
  if (cloud.has_normals() && !options.reestimate) {
    std::vector<Eigen::Vector3d> normals = cloud.normals;
    bool valid = true;
    for (auto& n : normals) {
      const double len = n.norm();
      valid = valid && std::isfinite(len) && len > 1e-6;
      if (!valid) break;
      n /= len;
    }
    if (valid) return normals;
  }
  std::vector<Eigen::Vector3d> normals =
      estimate_normals(cloud.positions, graph, nullptr, progress);
  std::optional<Eigen::Vector3d> view = options.viewpoint;
  if (!view && cloud.grid) view = cloud.sensor_origin.value_or(Eigen::Vector3d::Zero());
  if (view)
    orient_normals_toward(cloud.positions, *view, normals);
  else
    orient_normals_outward(cloud.positions, graph,
                           FreeSpace(cloud.positions, 2 * median_edge(cloud.positions, graph)),
                           normals, progress);
  return normals;
}

void orient_normals_toward(const std::vector<Eigen::Vector3d>& points,
                           const Eigen::Vector3d& viewpoint,
                           std::vector<Eigen::Vector3d>& normals) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (normals[i].dot(viewpoint - points[i]) < 0) normals[i] = -normals[i];
}

}  // namespace c2c
