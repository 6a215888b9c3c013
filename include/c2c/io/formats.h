// The individual readers behind read_scan, each parsing an in-memory file body. `path` is used in
// error messages only. Each throws c2c::Error naming the file, the line or element, and the
// problem.
#pragma once

#include <filesystem>
#include <string_view>

#include "c2c/core/point_cloud.h"
#include "c2c/io/read_options.h"

namespace c2c::io {

// PLY 1.0, ascii and binary (little/big endian): vertex x y z, nx ny nz, colours, intensity and any
// other scalar property as an attribute; face vertex_indices lists; obj_info num_cols/num_rows with
// an optional range_grid element (Stanford range images).
PointCloud parse_ply(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report);

// PCD v0.7 (PCL, ROS): ascii, binary, binary_compressed (LZF). NaN points are missing returns.
PointCloud parse_pcd(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report);

// LAS 1.0 to 1.4 (ASPRS lidar), point data record formats 0 to 10: positions, intensities, RGB,
// and classification, return number, number of returns, scanner channel, GPS time, user data and
// point source id as attributes. Compressed LAS (LAZ) is refused.
PointCloud parse_las(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report);

// Delimited text: XYZ, PTS (count line, x y z intensity r g b), CSV and TXT, with or without a
// header line naming the columns.
PointCloud parse_xyz(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report);

// Scan meshes. Polygons are fanned into triangles.
PointCloud parse_off(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report);
PointCloud parse_obj(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report);
PointCloud parse_stl(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report);

}  // namespace c2c::io
