#include "c2c/neigh/knn_index.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <nanoflann.hpp>

namespace c2c {

namespace {
struct Adaptor {
  const std::vector<Eigen::Vector3d>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>,
                                                 Adaptor, 3, std::uint32_t>;

// Nearer first, ties by id. Squared distances are never negative, so their bit patterns order
// as they do: integer comparisons, cheaper in sorts than floating-point ones.
constexpr auto closer = [](const Neighbor& a, const Neighbor& b) {
  const auto da = std::bit_cast<std::uint64_t>(a.squared_distance);
  const auto db = std::bit_cast<std::uint64_t>(b.squared_distance);
  return da < db || (da == db && a.id < b.id);
};

void sort_neighbors(std::vector<Neighbor>& v) { std::sort(v.begin(), v.end(), closer); }

// The points of a 3 x 3 x 3 block of cells around a query cell, coordinates apart.
struct BlockPoints {
  std::vector<PointId> ids;
  std::vector<double> x, y, z;
};

// The `want` nearest of p among the block's points into `list` (sorted), looked for within
// sqrt(r2) first; false when they are not provably p's nearest: the k-th is farther than the
// block's border [lo, hi].
bool nearest_in_block(const Eigen::Vector3d& p, std::size_t want, double r2, const BlockPoints& b,
                      const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::vector<double>& d2,
                      std::vector<Neighbor>& list) {
  const std::size_t m = b.ids.size();
  d2.resize(m);
  // (x^2 + y^2) + z^2, as the tree sums them, so that ties break the same way.
  for (std::size_t j = 0; j < m; ++j) {
    const double dx = p.x() - b.x[j], dy = p.y() - b.y[j], dz = p.z() - b.z[j];
    d2[j] = dx * dx + dy * dy + dz * dz;
  }
  list.resize(m);
  std::size_t w = 0;
  for (std::size_t j = 0; j < m; ++j) {  // (branch-free: about a fifth pass)
    list[w] = {b.ids[j], d2[j]};
    w += d2[j] <= r2;
  }
  if (w < want) {  // a sparse neighbourhood: all the block's points
    for (std::size_t j = 0; j < m; ++j) list[j] = {b.ids[j], d2[j]};
    w = m;
  }
  list.resize(w);
  std::nth_element(list.begin(), list.begin() + (want - 1), list.end(), closer);
  list.resize(want);
  std::sort(list.begin(), list.end(), closer);
  // Every point nearer than the k-th lies in the block when the block's border is farther.
  const double border = std::min((p - lo).minCoeff(), (hi - p).minCoeff());
  return list.back().squared_distance < border * border;
}

// Cell width for all_nearest: a little over the median k-th neighbour distance of a sample.
double cell_width(const KnnIndex& index, const std::vector<Eigen::Vector3d>& pts, std::size_t k) {
  const std::size_t n = pts.size();
  std::vector<double> kth;
  std::vector<Neighbor> nb;
  for (std::size_t s = 0; s < 256 && s < n; ++s) {
    index.nearest(pts[s * n / std::min<std::size_t>(n, 256)], static_cast<int>(k), nb);
    kth.push_back(std::sqrt(nb.back().squared_distance));
  }
  std::nth_element(kth.begin(), kth.begin() + kth.size() / 2, kth.end());
  return 1.25 * kth[kth.size() / 2];
}

}  // namespace

struct KnnIndex::Impl {
  explicit Impl(const std::vector<Eigen::Vector3d>& p)
      : adaptor{p}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {}
  Adaptor adaptor;
  Tree tree;
};

KnnIndex::KnnIndex(const std::vector<Eigen::Vector3d>& points)
    : impl_(std::make_unique<Impl>(points)) {}
KnnIndex::~KnnIndex() = default;
KnnIndex::KnnIndex(KnnIndex&&) noexcept = default;
KnnIndex& KnnIndex::operator=(KnnIndex&&) noexcept = default;

std::size_t KnnIndex::size() const { return impl_->adaptor.pts.size(); }

void KnnIndex::nearest(const Eigen::Vector3d& q, int k, std::vector<Neighbor>& out) const {
  const std::size_t want = std::min<std::size_t>(k > 0 ? k : 0, size());
  out.clear();
  if (want == 0) return;
  thread_local std::vector<std::uint32_t> ids;
  thread_local std::vector<double> d2;
  ids.resize(want);
  d2.resize(want);
  const std::size_t got = impl_->tree.knnSearch(q.data(), want, ids.data(), d2.data());
  out.reserve(got);
  for (std::size_t i = 0; i < got; ++i) out.push_back({static_cast<PointId>(ids[i]), d2[i]});
  sort_neighbors(out);
}

std::vector<Neighbor> KnnIndex::nearest(const Eigen::Vector3d& q, int k) const {
  std::vector<Neighbor> out;
  nearest(q, k, out);
  return out;
}

void KnnIndex::all_nearest(int k,
                           const std::function<void(std::size_t, std::span<const Neighbor>)>& visit,
                           std::string_view stage, const ProgressFn& progress) const {
  const std::vector<Eigen::Vector3d>& pts = impl_->adaptor.pts;
  const std::size_t n = pts.size();
  const std::size_t want = std::min<std::size_t>(k > 0 ? k : 0, n);
  if (want == 0) return;
  std::atomic<std::size_t> done{0};
  auto count = [&](std::size_t m) {
    const std::size_t d = done.fetch_add(m) + m;
    if (progress && (d * 20 / n) != ((d - m) * 20 / n)) progress(stage, double(d) / n);
  };
  const double h = cell_width(*this, pts, want);
  // Cells keyed by their integer coordinates (21 bits each); too fine a grid (all points
  // coincide, or a bounding box over 2^21 cells wide) leaves every point to the tree.
  const BoundingBox box = bounding_box(pts);
  const Eigen::Vector3d lo = box.min;
  const bool cells = h > 0 && (box.extent() / h).maxCoeff() < double(1 << 20);
  auto cell_of = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d c = (p - lo) / h;
    return std::array<std::int64_t, 3>{std::int64_t(c.x()), std::int64_t(c.y()),
                                       std::int64_t(c.z())};
  };
  auto key_of = [](const std::array<std::int64_t, 3>& c) {
    return std::uint64_t(c[0]) << 42 | std::uint64_t(c[1]) << 21 | std::uint64_t(c[2]);
  };
  std::vector<std::pair<std::uint64_t, PointId>> keyed(cells ? n : 0);
  tbb::parallel_for(std::size_t{0}, keyed.size(), [&](std::size_t i) {
    keyed[i] = {key_of(cell_of(pts[i])), static_cast<PointId>(i)};
  });
  tbb::parallel_sort(keyed.begin(), keyed.end());
  std::vector<std::size_t> starts;  // of each cell's run in `keyed`, and the end
  for (std::size_t i = 0; i < keyed.size(); ++i)
    if (i == 0 || keyed[i].first != keyed[i - 1].first) starts.push_back(i);
  const std::size_t cell_count = starts.size();
  starts.push_back(keyed.size());
  // The cells (x, y, z - 1 .. z + 1) are consecutive keys: one search finds the three.
  auto runs_from = [&](std::uint64_t key) {
    return std::lower_bound(starts.begin(), starts.end() - 1, key,
                            [&](std::size_t s, std::uint64_t k2) { return keyed[s].first < k2; });
  };
  constexpr std::size_t kCrowded = 8192;  // candidates beyond which the tree is faster
  const double r2 = h * h;                // the nearest are looked for within h first
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cell_count, 16), [&](const auto& r) {
    BlockPoints block;
    std::vector<double> d2;
    std::vector<Neighbor> list;
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      const std::size_t b = starts[c], e = starts[c + 1];
      const auto cc = cell_of(pts[keyed[b].second]);
      block.ids.clear();
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          const std::array<std::int64_t, 3> q{cc[0] + dx, cc[1] + dy,
                                              std::max<std::int64_t>(cc[2] - 1, 0)};
          if (q[0] < 0 || q[1] < 0) continue;
          const std::uint64_t last = key_of({q[0], q[1], cc[2] + 1});
          for (auto it = runs_from(key_of(q)); it != starts.end() - 1 && keyed[*it].first <= last;
               ++it)
            for (std::size_t j = *it; j < *(it + 1); ++j) block.ids.push_back(keyed[j].second);
        }
      const std::size_t m = block.ids.size();
      block.x.resize(m);
      block.y.resize(m);
      block.z.resize(m);
      for (std::size_t j = 0; j < m; ++j) {
        block.x[j] = pts[block.ids[j]].x();
        block.y[j] = pts[block.ids[j]].y();
        block.z[j] = pts[block.ids[j]].z();
      }
      const Eigen::Vector3d block_lo =
          lo + h * Eigen::Vector3d(double(cc[0] - 1), double(cc[1] - 1), double(cc[2] - 1));
      const Eigen::Vector3d block_hi = block_lo + Eigen::Vector3d::Constant(3 * h);
      for (std::size_t s = b; s < e; ++s) {
        const std::size_t i = static_cast<std::size_t>(keyed[s].second);
        const Eigen::Vector3d& p = pts[i];
        const bool exact = m >= want && m <= kCrowded &&
                           nearest_in_block(p, want, r2, block, block_lo, block_hi, d2, list);
        if (!exact) nearest(p, static_cast<int>(want), list);
        visit(i, list);
      }
      count(e - b);
    }
  });
  if (!cells)
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
      std::vector<Neighbor> list;
      for (std::size_t s = r.begin(); s != r.end(); ++s) {
        const std::size_t i = impl_->tree.vAcc[s];
        nearest(pts[i], static_cast<int>(want), list);
        visit(i, list);
      }
      count(r.size());
    });
}

std::vector<Neighbor> KnnIndex::within(const Eigen::Vector3d& q, double radius) const {
  std::vector<std::pair<std::uint32_t, double>> found;
  nanoflann::SearchParams params;
  params.sorted = false;
  impl_->tree.radiusSearch(q.data(), radius * radius, found, params);
  std::vector<Neighbor> out;
  out.reserve(found.size());
  for (const auto& [id, d2] : found) out.push_back({static_cast<PointId>(id), d2});
  sort_neighbors(out);
  return out;
}

}  // namespace c2c
