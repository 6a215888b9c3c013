#include "c2c/eval/surface_distance.h"

#include <algorithm>
#include <cmath>

#include "c2c/core/error.h"
#include "c2c/neigh/knn_index.h"

namespace c2c::eval {

SurfaceDistance two_sided_distance(const std::vector<Eigen::Vector3d>& a,
                                   const std::vector<Eigen::Vector3d>& b, double diagonal,
                                   const std::vector<Eigen::Vector3d>& a_normals,
                                   const std::vector<Eigen::Vector3d>& b_normals) {
  if (a.empty() || b.empty() || !(diagonal > 0))
    throw Error(ErrorCode::kInput,
                "surface distance: needs samples on both surfaces and a diagonal");
  std::vector<double> d;
  d.reserve(a.size() + b.size());
  auto one_way = [&d](const std::vector<Eigen::Vector3d>& from,
                      const std::vector<Eigen::Vector3d>& to,
                      const std::vector<Eigen::Vector3d>& to_normals) {
    const KnnIndex index(to);
    std::vector<Neighbor> nb;
    for (const auto& p : from) {
      index.nearest(p, 1, nb);
      const PointId q = nb.front().id;
      d.push_back(to_normals.empty() ? std::sqrt(nb.front().squared_distance)
                                     : std::abs(to_normals[q].dot(p - to[q])));
    }
  };
  if ((!a_normals.empty() && a_normals.size() != a.size()) ||
      (!b_normals.empty() && b_normals.size() != b.size()))
    throw Error(ErrorCode::kInput, "surface distance: one normal per sample expected");
  one_way(a, b, b_normals);
  one_way(b, a, a_normals);
  SurfaceDistance out;
  for (double x : d) out.mean += x;
  out.mean /= double(d.size()) * diagonal;
  const auto k = static_cast<std::ptrdiff_t>(0.95 * double(d.size() - 1));
  std::nth_element(d.begin(), d.begin() + k, d.end());
  out.p95 = d[k] / diagonal;
  out.max = *std::max_element(d.begin(), d.end()) / diagonal;
  return out;
}

}  // namespace c2c::eval
