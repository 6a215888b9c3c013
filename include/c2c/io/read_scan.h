// read_scan: opens any supported scan file, detecting its format from its content first and its
// extension second. Point clouds: PLY, PCD, LAS, XYZ/PTS/CSV/TXT. Scan meshes: PLY, OFF, OBJ, STL.
#pragma once

#include <filesystem>
#include <string>

#include "c2c/core/point_cloud.h"
#include "c2c/io/read_options.h"

namespace c2c::io {

enum class ScanFormat { kPly, kPcd, kLas, kXyz, kOff, kObj, kStl };

std::string format_name(ScanFormat f);

// Throws c2c::Error(kFormat) naming the file when neither content nor extension is recognised.
ScanFormat detect_format(const std::filesystem::path& path, std::string_view head);

// Reads the file; the result always has at least one point with finite coordinates.
PointCloud read_scan(const std::filesystem::path& path, const ReadOptions& options = {},
                     ReadReport* report = nullptr);

}  // namespace c2c::io
