#include "c2c/core/point_cloud.h"

#include <algorithm>
#include <cstdint>

#include "c2c/core/error.h"

namespace c2c {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw Error(ErrorCode::kInternal, "inconsistent point cloud: " + what);
}
}  // namespace

void PointCloud::check_consistent() const {
  const std::size_t n = size();
  require(normals.empty() || normals.size() == n, "normals count");
  require(colors.empty() || colors.size() == n, "colours count");
  require(intensities.empty() || intensities.size() == n, "intensities count");
  for (const auto& [name, values] : attributes) require(values.size() == n, "attribute " + name);
  for (const Triangle& t : triangles)
    for (PointId v : t) require(v >= 0 && static_cast<std::size_t>(v) < n, "triangle index");
  if (grid) {
    require(grid->pixel.size() == n, "grid pixel count");
    const std::int64_t cells = std::int64_t{grid->width} * grid->height;
    std::vector<char> seen(static_cast<std::size_t>(cells), 0);
    for (std::int32_t px : grid->pixel) {
      require(px >= 0 && px < cells, "grid pixel range");
      require(!seen[px], "grid pixel used twice");
      seen[px] = 1;
    }
  }
}

std::optional<Eigen::Vector3d> PointCloud::scanner_position() const {
  if (sensor_origin) return sensor_origin;
  if (grid) return Eigen::Vector3d::Zero();
  return std::nullopt;
}

BoundingBox bounding_box(std::span<const Eigen::Vector3d> points) {
  BoundingBox box;
  if (points.empty()) return box;
  box.min = box.max = points.front();
  for (const auto& p : points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

namespace {
// The low 21 bits of v spread to every third bit.
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

template <typename T>
std::vector<T> gather(const std::vector<T>& v, std::span<const PointId> order) {
  if (v.empty()) return {};
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  return out;
}
}  // namespace

std::vector<PointId> spatial_order(const std::vector<Eigen::Vector3d>& points) {
  const BoundingBox box = bounding_box(points);
  const double extent = box.extent().maxCoeff();
  const double scale = extent > 0 ? double((1 << 21) - 1) / extent : 0;
  std::vector<std::pair<std::uint64_t, PointId>> keyed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d q = ((points[i] - box.min) * scale).cwiseMax(0.0);
    keyed[i] = {spread3(std::uint64_t(q.x())) << 2 | spread3(std::uint64_t(q.y())) << 1 |
                    spread3(std::uint64_t(q.z())),
                static_cast<PointId>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<PointId> order(points.size());
  for (std::size_t k = 0; k < keyed.size(); ++k) order[k] = keyed[k].second;
  return order;
}

PointCloud permuted(const PointCloud& cloud, std::span<const PointId> order) {
  if (order.size() != cloud.size())
    throw Error(ErrorCode::kInternal, "permuted: the order does not hold every point once");
  std::vector<PointId> position(cloud.size(), -1);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const PointId i = order[k];
    if (i < 0 || static_cast<std::size_t>(i) >= cloud.size() || position[i] >= 0)
      throw Error(ErrorCode::kInternal, "permuted: the order does not hold every point once");
    position[i] = static_cast<PointId>(k);
  }
  PointCloud out;
  out.positions = gather(cloud.positions, order);
  out.normals = gather(cloud.normals, order);
  out.colors = gather(cloud.colors, order);
  out.intensities = gather(cloud.intensities, order);
  for (const auto& [name, values] : cloud.attributes) out.attributes[name] = gather(values, order);
  if (cloud.grid)
    out.grid = GridShape{cloud.grid->width, cloud.grid->height, gather(cloud.grid->pixel, order)};
  out.triangles.reserve(cloud.triangles.size());
  for (const Triangle& t : cloud.triangles)
    out.triangles.push_back({position[t[0]], position[t[1]], position[t[2]]});
  out.sensor_origin = cloud.sensor_origin;
  return out;
}

}  // namespace c2c
