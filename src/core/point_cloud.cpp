#include "c2c/core/point_cloud.h"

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

BoundingBox bounding_box(const std::vector<Eigen::Vector3d>& points) {
  BoundingBox box;
  if (points.empty()) return box;
  box.min = box.max = points.front();
  for (const auto& p : points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

}  // namespace c2c
