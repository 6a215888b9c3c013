// The length unit a scan's coordinates are in, when the user does not say: no scan format here
// records one, so it comes from the format's convention where it has one, else from the extent.
#pragma once

#include <string>

#include "c2c/core/point_cloud.h"

namespace c2c::io {

struct LengthUnit {
  std::string name;    // as STEP and IGES headers take it: "M", "MM", ...
  std::string source;  // why: "given", or the rule that decided, for the report
};

// Scans under this many units across are taken to be in metres: a part scanned in millimetres is
// over 10 mm across (the library's smallest is 40 mm), a depth camera's or a phone's scene in
// metres is 0.3 to 10 m.
constexpr double kMetresBelow = 10;

// `format` is ReadReport::format. PCD files are in metres (PCL's and ROS's convention), LAS files
// too (georeferenced lidar is in metres or feet, metres the common case); any other scan is in
// metres when its bounding box's diagonal is under kMetresBelow, else in millimetres.
LengthUnit infer_unit(const std::string& format, const PointCloud& cloud);

}  // namespace c2c::io
