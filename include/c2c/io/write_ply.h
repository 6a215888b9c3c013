// Binary little-endian PLY writer with every per-point array of the cloud (normals, colours,
// intensity, attributes such as face id and residual), triangles and the range grid, so results
// open in CloudCompare and MeshLab. Writes through a temporary file: never a partial file.
#pragma once

#include <filesystem>

#include "c2c/core/point_cloud.h"

namespace c2c::io {

enum class PlyEncoding { kBinaryLittleEndian, kBinaryBigEndian, kAscii };

void write_ply(const std::filesystem::path& path, const PointCloud& cloud,
               PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian);

}  // namespace c2c::io
