#include "c2c/io/length_unit.h"

#include <gtest/gtest.h>

namespace c2c {
namespace {

PointCloud box(double size) {
  PointCloud c;
  c.positions = {{0, 0, 0}, {size, size, size}};
  return c;
}

TEST(LengthUnit, PcdFilesAreInMetresWhateverTheirExtent) {
  const io::LengthUnit u = io::infer_unit("pcd", box(100));
  EXPECT_EQ(u.name, "M");
  EXPECT_NE(u.source.find("PCD"), std::string::npos) << u.source;
}

TEST(LengthUnit, LasFilesAreInMetresWhateverTheirExtent) {
  const io::LengthUnit u = io::infer_unit("las", box(5000));
  EXPECT_EQ(u.name, "M");
  EXPECT_NE(u.source.find("LAS"), std::string::npos) << u.source;
}

TEST(LengthUnit, OtherScansByTheirExtent) {
  // A 1.7-m depth-camera scene and a 1.7-mm one; a 60-mm part just either side of 10 units.
  EXPECT_EQ(io::infer_unit("ply", box(1)).name, "M");
  EXPECT_EQ(io::infer_unit("xyz", box(9.9 / std::sqrt(3.0))).name, "M");
  const io::LengthUnit mm = io::infer_unit("stl", box(10.1 / std::sqrt(3.0)));
  EXPECT_EQ(mm.name, "MM");
  EXPECT_NE(mm.source.find("10.1"), std::string::npos) << mm.source;
  EXPECT_EQ(io::infer_unit("ply", box(60)).name, "MM");
}

}  // namespace
}  // namespace c2c
