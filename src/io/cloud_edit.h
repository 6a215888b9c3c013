// Internal to io: operations on a freshly read cloud shared by the readers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "c2c/core/point_cloud.h"
#include "c2c/io/read_options.h"

namespace c2c::io::detail {

// Keeps the points whose mask entry is non-zero, compacting every per-point array, the grid
// pixels and the triangles (a triangle touching a dropped point is dropped).
void keep_points(PointCloud& cloud, const std::vector<char>& keep);

// True when p is a missing return in a range grid: a non-finite or exactly zero position.
bool is_missing_return(const Eigen::Vector3d& p);

// Turns rows in file order into a width x height range grid; missing returns are dropped and
// counted. Throws c2c::Error naming the file when the row count is not width * height.
void apply_grid(PointCloud& cloud, GridSize size, const std::filesystem::path& path,
                ReadReport& report);

void add_warning(ReadReport& report, std::string text);

// A colour channel as a byte: `v` in 0..255 (or in 0..1 when `unit`), rounded and clamped; NaN
// is 0.
inline std::uint8_t colour_byte(double v, bool unit = false) {
  const double s = unit ? v * 255.0 : v;
  return s >= 0 ? static_cast<std::uint8_t>(std::min(std::round(s), 255.0))
                : 0;  // NaN fails s >= 0
}

}  // namespace c2c::io::detail

namespace c2c::io::detail {
// Fans a polygon of already range-checked vertex ids into triangles, dropping (and counting)
// triangles with a repeated vertex.
void add_polygon(PointCloud& cloud, const std::vector<PointId>& polygon, ReadReport& report);
}  // namespace c2c::io::detail
