#include "c2c/neigh/knn_index.h"

#include <algorithm>
#include <nanoflann.hpp>

namespace c2c {

namespace {
struct Adaptor {
  const std::vector<Eigen::Vector3d>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>,
                                                 Adaptor, 3, std::uint32_t>;

void sort_neighbors(std::vector<Neighbor>& v) {
  std::sort(v.begin(), v.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.squared_distance < b.squared_distance ||
           (a.squared_distance == b.squared_distance && a.id < b.id);
  });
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

std::span<const std::uint32_t> KnnIndex::spatial_order() const { return impl_->tree.vAcc; }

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
