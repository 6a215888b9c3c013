#include <gtest/gtest.h>
#include <lzf.h>

#include <bit>
#include <cmath>

#include "c2c/core/error.h"
#include "c2c/io/read_scan.h"
#include "test_util.h"

namespace c2c {
namespace {

using test::TempDir;
using test::write_file;

// A 3 x 2 organised cloud with fields x y z rgb(F4 packed) label(U4); pixel 1 is a missing return.
struct Pt {
  float x, y, z;
  std::uint32_t rgb;
  std::uint32_t label;
};
std::vector<Pt> points() {
  const float nan = std::nanf("");
  return {{0, 0, 1, 0x00ff0000u, 1},  {nan, nan, nan, 0, 0},      {2, 0, 1, 0x0000ff00u, 21},
          {0, 1, 1, 0x000000ffu, 21}, {1, 1, 1, 0x00102030u, 31}, {2, 1, 1, 0, 2}};
}
std::string header(const std::string& data) {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb label\n"
         "SIZE 4 4 4 4 4\nTYPE F F F F U\nCOUNT 1 1 1 1 1\nWIDTH 3\nHEIGHT 2\n"
         "VIEWPOINT 0.5 0 0 1 0 0 0\nPOINTS 6\nDATA " +
         data + "\n";
}

void expect_cloud(const PointCloud& c) {
  ASSERT_EQ(c.size(), 5u);
  ASSERT_TRUE(c.grid);
  EXPECT_EQ(c.grid->width, 3);
  EXPECT_EQ(c.grid->height, 2);
  EXPECT_EQ(c.grid->pixel, (std::vector<std::int32_t>{0, 2, 3, 4, 5}));
  EXPECT_EQ(c.positions[1], Eigen::Vector3d(2, 0, 1));
  EXPECT_EQ(c.colors[0], (Rgb{255, 0, 0}));
  EXPECT_EQ(c.colors[1], (Rgb{0, 255, 0}));
  EXPECT_EQ(c.colors[3], (Rgb{0x10, 0x20, 0x30}));
  EXPECT_EQ(c.attributes.at("label"), (std::vector<double>{1, 21, 21, 31, 2}));
  ASSERT_TRUE(c.sensor_origin);
  EXPECT_EQ(*c.sensor_origin, Eigen::Vector3d(0.5, 0, 0));
}

TEST(PcdReader, Ascii) {
  TempDir dir;
  std::string body;
  for (const Pt& p : points()) {
    char line[200];
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g %u\n", p.x, p.y, p.z,
                  std::bit_cast<float>(p.rgb), p.label);
    body += line;
  }
  expect_cloud(io::read_scan(write_file(dir / "a.pcd", header("ascii") + body)));
}

TEST(PcdReader, Binary) {
  TempDir dir;
  std::string body;
  for (const Pt& p : points()) body += test::bytes_of(p);
  expect_cloud(io::read_scan(write_file(dir / "b.pcd", header("binary") + body)));
}

TEST(PcdReader, BinaryCompressedLzf) {
  TempDir dir;
  // Field-major layout: all x, then all y, ... as PCL writes it.
  std::string soa;
  for (int f = 0; f < 5; ++f)
    for (const Pt& p : points()) soa += std::string(reinterpret_cast<const char*>(&p) + 4 * f, 4);
  std::string packed(soa.size() * 2 + 16, '\0');
  const unsigned n = lzf_compress(soa.data(), soa.size(), packed.data(), packed.size());
  ASSERT_GT(n, 0u);
  packed.resize(n);
  const std::string body =
      test::bytes_of(std::uint32_t(n)) + test::bytes_of(std::uint32_t(soa.size())) + packed;
  const auto f = write_file(dir / "c.pcd", header("binary_compressed") + body);
  expect_cloud(io::read_scan(f));
  // Corrupt LZF data is reported, not read as garbage: the first control byte made a back
  // reference, to before the start of the output.
  std::string bad = header("binary_compressed") + body;
  bad[header("binary_compressed").size() + 8] = '\xff';
  try {
    io::read_scan(write_file(dir / "bad.pcd", bad));
    FAIL() << "corrupt LZF data was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_NE(std::string(e.what()).find("LZF data is corrupt"), std::string::npos) << e.what();
  }
}

TEST(PcdReader, AnRgbFieldOfOtherThanFourBytesIsAnAttributeNotAColour) {
  TempDir dir;
  std::string body;
  for (float v : {1.f, 2.f, 3.f}) body += test::bytes_of(v);
  body +=
      test::bytes_of(std::uint16_t{7});  // the last point's rgb: two bytes, at the end of the file
  const PointCloud c = io::read_scan(write_file(
      dir / "rgb2.pcd",
      "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 2\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 1\n"
      "HEIGHT 1\nPOINTS 1\nDATA binary\n" +
          body));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FALSE(c.has_colors());
  EXPECT_EQ(c.attributes.at("rgb"), std::vector<double>{7});
}

TEST(PcdReader, WidthTimesHeightMustMatchPoints) {
  TempDir dir;
  std::string h = header("ascii");
  h.replace(h.find("POINTS 6"), 8, "POINTS 7");
  EXPECT_THROW(io::read_scan(write_file(dir / "w.pcd", h + "0 0 0 0 0\n")), Error);
}

}  // namespace
}  // namespace c2c
