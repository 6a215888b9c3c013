#include "cloud_edit.h"

#include "c2c/core/error.h"

namespace c2c::io::detail {

namespace {
template <typename T>
void compact(std::vector<T>& v, const std::vector<char>& keep) {
  if (v.empty()) return;
  std::size_t j = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (keep[i]) v[j++] = v[i];
  v.resize(j);
}
}  // namespace

void keep_points(PointCloud& cloud, const std::vector<char>& keep) {
  std::vector<PointId> new_id(cloud.size(), -1);
  PointId next = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (keep[i]) new_id[i] = next++;
  compact(cloud.positions, keep);
  compact(cloud.normals, keep);
  compact(cloud.colors, keep);
  compact(cloud.intensities, keep);
  for (auto& [name, values] : cloud.attributes) compact(values, keep);
  if (cloud.grid) compact(cloud.grid->pixel, keep);
  std::size_t t = 0;
  for (const Triangle& tri : cloud.triangles) {
    const Triangle mapped{new_id[tri[0]], new_id[tri[1]], new_id[tri[2]]};
    if (mapped[0] >= 0 && mapped[1] >= 0 && mapped[2] >= 0) cloud.triangles[t++] = mapped;
  }
  cloud.triangles.resize(t);
}

bool is_missing_return(const Eigen::Vector3d& p) {
  return !p.allFinite() || (p.x() == 0 && p.y() == 0 && p.z() == 0);
}

void apply_grid(PointCloud& cloud, GridSize size, const std::filesystem::path& path,
                ReadReport& report) {
  if (size.width <= 0 || size.height <= 0)
    throw Error(ErrorCode::kUsage, path.string() + ": grid size must be positive");
  const std::uint64_t cells = std::uint64_t(size.width) * std::uint64_t(size.height);
  if (cells != cloud.size())
    throw Error(ErrorCode::kFormat, path.string() + ": a " + std::to_string(size.width) + "x" +
                                        std::to_string(size.height) + " grid needs " +
                                        std::to_string(cells) + " rows, the file has " +
                                        std::to_string(cloud.size()));
  GridShape grid{size.width, size.height, {}};
  grid.pixel.resize(cloud.size());
  std::vector<char> keep(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    grid.pixel[i] = static_cast<std::int32_t>(i);
    keep[i] = !is_missing_return(cloud.positions[i]);
    if (!keep[i]) ++report.missing_returns;
  }
  cloud.grid = std::move(grid);
  keep_points(cloud, keep);
}

void add_warning(ReadReport& report, std::string text) {
  constexpr std::size_t kMaxWarnings = 20;
  if (report.warnings.size() < kMaxWarnings) report.warnings.push_back(std::move(text));
}

}  // namespace c2c::io::detail

namespace c2c::io::detail {
void add_polygon(PointCloud& cloud, const std::vector<PointId>& polygon, ReadReport& report) {
  for (std::size_t j = 1; j + 1 < polygon.size(); ++j) {
    const Triangle t{polygon[0], polygon[j], polygon[j + 1]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++report.degenerate_faces;
      continue;
    }
    cloud.triangles.push_back(t);
  }
}
}  // namespace c2c::io::detail
