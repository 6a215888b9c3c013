#include "c2c/io/length_unit.h"

#include <sstream>

namespace c2c::io {

LengthUnit infer_unit(const std::string& format, const PointCloud& cloud) {
  if (format == "pcd") return {"M", "PCD files are in metres (the PCL convention)"};
  if (format == "las")
    return {"M", "LAS files are taken to be in metres (georeferenced in metres or feet)"};
  const double diagonal = bounding_box(cloud.positions).diagonal();
  std::ostringstream why;
  why << "the scan is " << diagonal << " units across ("
      << (diagonal < kMetresBelow ? "under " : "at least ") << kMetresBelow << ")";
  return {diagonal < kMetresBelow ? "M" : "MM", why.str()};
}

}  // namespace c2c::io
