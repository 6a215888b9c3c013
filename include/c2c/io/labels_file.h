// Per-point integer files: one line per point of whitespace-separated integers, empty lines and
// '#' lines skipped. `convert --labels` writes one column (the face of each point read, -1 for
// none); a synthetic scan's SCAN.gt.txt has two (face, group; -1 -1 for an outlier).
#pragma once

#include <filesystem>
#include <span>
#include <vector>

namespace c2c::io {

// Through an AtomicFile: no partial file on failure (c2c::Error kIo).
void write_labels(const std::filesystem::path& path, std::span<const int> labels);

// The integer in `column` (0-based) of every line. c2c::Error kFileNotFound / kIo, or kFormat
// naming the file and line of a missing value, a non-integer or one outside the int range.
std::vector<int> read_labels(const std::filesystem::path& path, int column = 0);

}  // namespace c2c::io
