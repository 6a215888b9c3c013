// Options shared by all scan readers, and what a reader reports besides the cloud.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace c2c::io {

struct GridSize {
  int width = 0;
  int height = 0;
};

struct ReadOptions {
  // Text formats: skip lines that do not parse (a truncated last line, a stray header) instead
  // of failing; each skipped line is listed in ReadReport::warnings.
  bool skip_bad_lines = false;
  // Treat the points, in file order, as a row-major range grid of this size (--grid W,H).
  // Rows with non-finite or all-zero coordinates are then missing returns, not errors.
  std::optional<GridSize> grid;
};

struct ReadReport {
  std::string format;               // "ply", "pcd", "las", "xyz", "off", "obj", "stl"
  std::size_t missing_returns = 0;  // grid cells / NaN points that are not points
  std::size_t skipped_lines = 0;
  std::size_t degenerate_faces = 0;   // polygons with repeated vertices, dropped
  std::vector<std::string> warnings;  // capped; the first ones are the informative ones
};

}  // namespace c2c::io
