// KnnIndex: k-nearest-neighbour and radius queries over a point set (a nanoflann k-d tree behind
// a small facade, so that no third-party type appears in the interface).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "c2c/core/point_cloud.h"
#include "c2c/core/progress.h"

namespace c2c {

struct Neighbor {
  PointId id;
  double squared_distance;
};

class KnnIndex {
 public:
  // Keeps a reference to `points`: they must outlive the index and stay unchanged.
  explicit KnnIndex(const std::vector<Eigen::Vector3d>& points);
  ~KnnIndex();
  KnnIndex(KnnIndex&&) noexcept;
  KnnIndex& operator=(KnnIndex&&) noexcept;

  std::size_t size() const;
  // The min(k, size()) nearest points to q, nearest first (q itself included when it is a point).
  // Ties are broken by id, so results do not depend on the tree's construction.
  std::vector<Neighbor> nearest(const Eigen::Vector3d& q, int k) const;
  // Into `out`, reusing its storage (the hot-path form).
  void nearest(const Eigen::Vector3d& q, int k, std::vector<Neighbor>& out) const;
  // nearest(p, k) of every point p of the index, at once: visit(i, list) is called once per point
  // i, in parallel (TBB) and in no fixed order, with the list nearest() would give (the same
  // points; ties at the k-th broken by id). Points are gathered in cells about as wide as a
  // typical k-th neighbour distance and each point's nearest picked among its cell and the 26
  // around it, which is exact when the k-th is no farther than the block's border; the tree
  // answers for the others (isolated points, crowded cells). On a 1M-point scan, 1.4x (k = 13)
  // to 1.6x (k = 65) faster than a tree query per point.
  void all_nearest(int k, const std::function<void(std::size_t, std::span<const Neighbor>)>& visit,
                   std::string_view stage = {}, const ProgressFn& progress = {}) const;
  // All points within `radius` of q, nearest first.
  std::vector<Neighbor> within(const Eigen::Vector3d& q, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace c2c
