#include "c2c/neigh/free_space.h"

#include <algorithm>
#include <cmath>

namespace c2c {

FreeSpace::FreeSpace(const std::vector<Eigen::Vector3d>& points, double cell) : cell_(cell) {
  if (points.empty() || !(cell > 0)) return;
  lo_ = hi_ = points[0];
  for (const Eigen::Vector3d& p : points) lo_ = lo_.cwiseMin(p), hi_ = hi_.cwiseMax(p);
  constexpr double kMaxCells = 1 << 20;  // 21 bits a coordinate in a key
  if (!(((hi_ - lo_) / cell).maxCoeff() + 2 < kMaxCells)) return;
  occupied_.reserve(points.size() / 4);  // a cell of two spacings holds about four points
  for (const Eigen::Vector3d& p : points) occupied_.insert(key(p));
}

std::uint64_t FreeSpace::key(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d c = ((p - lo_) / cell_).array().floor();
  return (std::uint64_t(c.x()) << 42) | (std::uint64_t(c.y()) << 21) | std::uint64_t(c.z());
}

bool FreeSpace::escapes(const Eigen::Vector3d& p, const Eigen::Vector3d& d) const {
  const double length = d.norm();
  if (occupied_.empty() || !p.allFinite() || !(length > 0) || !std::isfinite(length)) return false;
  // A surface the ray crosses occupies a few cells along it; one it runs along (a wall beside a
  // table's point, the ray up) many: only a crossing stops the ray.
  constexpr int kCrossing = 4;
  const Eigen::Vector3d step = (cell_ / length) * d;
  // No ray inside the box is longer than its diagonal.
  const auto steps = static_cast<std::size_t>(std::ceil((hi_ - lo_).norm() / cell_)) + 4;
  int run = 0;
  Eigen::Vector3d q = p + 3 * step;
  for (std::size_t k = 0; k < steps; ++k, q += step) {
    if ((q.array() < lo_.array()).any() || (q.array() > hi_.array()).any())
      return run == 0 || run > kCrossing;
    if (occupied_.count(key(q))) {
      ++run;
    } else {
      if (run > 0 && run <= kCrossing) return false;
      run = 0;
    }
  }
  return run == 0 || run > kCrossing;
}

int FreeSpace::sense(const std::vector<Eigen::Vector3d>& points,
                     const std::vector<Eigen::Vector3d>& normals, std::span<const PointId> ids,
                     double min_decided, std::size_t samples) const {
  if (ids.empty() || occupied_.empty()) return 0;
  const std::size_t stride =
      std::max<std::size_t>(1, ids.size() / std::max<std::size_t>(1, samples));
  std::size_t out = 0, in = 0, rays = 0;
  for (std::size_t k = 0; k < ids.size(); k += stride, ++rays) {
    const Eigen::Vector3d& p = points[ids[k]];
    const Eigen::Vector3d& n = normals[ids[k]];
    if (!n.allFinite() || n.squaredNorm() == 0) continue;
    const bool ahead = escapes(p, n), behind = escapes(p, -n);
    out += ahead && !behind;
    in += behind && !ahead;
  }
  if (out + in < std::max(10.0, min_decided * double(rays))) return 0;
  return out >= 3 * in ? 1 : in >= 3 * out ? -1 : 0;
}

}  // namespace c2c
