#include <gtest/gtest.h>

#include "c2c/core/draws.h"
#include "c2c/core/error.h"
#include "c2c/io/read_scan.h"
#include "c2c/io/write_ply.h"
#include "test_util.h"

namespace c2c {
namespace {

using test::TempDir;
using test::write_file;

PointCloud sample_cloud() {
  PointCloud c;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int i = 0; i < 50; ++i) {
    c.positions.push_back(draw_vector(u, rng));
    c.normals.push_back(test::random_unit(rng));
    c.colors.push_back(Rgb{static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(2 * i), 200});
    c.intensities.push_back(static_cast<float>(i) * 0.5f);
    c.attributes["face"].push_back(i % 3 - 1);
    c.attributes["residual"].push_back(0.001 * i);
  }
  for (int i = 0; i + 2 < 50; i += 3) c.triangles.push_back({i, i + 1, i + 2});
  return c;
}

void expect_same(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.positions[i], b.positions[i]) << i;  // doubles are written exactly
    // Normals are written as floats: ~6e-8 per unit component, ~1e-7 in all; 1e-6 is a margin.
    EXPECT_NEAR((a.normals[i] - b.normals[i]).norm(), 0, 1e-6);
    EXPECT_EQ(a.colors[i], b.colors[i]);
    EXPECT_FLOAT_EQ(a.intensities[i], b.intensities[i]);
  }
  EXPECT_EQ(a.attributes, b.attributes);
  EXPECT_EQ(a.triangles, b.triangles);
}

class PlyRoundTrip : public ::testing::TestWithParam<io::PlyEncoding> {};

TEST_P(PlyRoundTrip, KeepsEveryPerPointArrayAndTriangles) {
  TempDir dir;
  const PointCloud c = sample_cloud();
  io::write_ply(dir / "c.ply", c, GetParam());
  io::ReadReport report;
  const PointCloud back = io::read_scan(dir / "c.ply", {}, &report);
  EXPECT_EQ(report.format, "ply");
  expect_same(c, back);
}

TEST_P(PlyRoundTrip, KeepsRangeGridAndSensorOrigin) {
  TempDir dir;
  PointCloud c;
  c.grid = GridShape{4, 3, {}};
  c.sensor_origin = Eigen::Vector3d(0.1, -123.456789012345, 1e6 / 3);
  for (int px : {0, 1, 2, 5, 6, 11}) {  // the other cells are missing returns
    c.positions.emplace_back(px % 4, px / 4, 1.0 + 0.01 * px);
    c.grid->pixel.push_back(px);
  }
  io::write_ply(dir / "g.ply", c, GetParam());
  const PointCloud back = io::read_scan(dir / "g.ply");
  ASSERT_TRUE(back.grid);
  EXPECT_EQ(back.grid->width, 4);
  EXPECT_EQ(back.grid->height, 3);
  EXPECT_EQ(back.grid->pixel, c.grid->pixel);
  EXPECT_EQ(back.positions, c.positions);
  ASSERT_TRUE(back.sensor_origin);
  EXPECT_EQ(*back.sensor_origin, *c.sensor_origin);  // 17 digits: exact
}

INSTANTIATE_TEST_SUITE_P(Encodings, PlyRoundTrip,
                         ::testing::Values(io::PlyEncoding::kBinaryLittleEndian,
                                           io::PlyEncoding::kBinaryBigEndian,
                                           io::PlyEncoding::kAscii));

TEST(PlyReader, FloatColoursAndUnknownPropertiesOfEveryType) {
  TempDir dir;
  // A vertex with float colours in [0, 1], a list property and scalars of odd types in between.
  std::string body;
  auto put = [&body](auto v) { body += test::bytes_of(v); };
  for (int i = 0; i < 2; ++i) {
    put(std::int16_t{-3});
    put(float(i));
    put(float(2 * i));
    put(std::uint8_t{2});
    put(std::int32_t{7});
    put(std::int32_t{8});  // list of two ints, skipped
    put(float(3 * i));
    put(1.0f);
    put(0.5f);
    put(0.0f);
    put(double(i + 0.25));
  }
  const std::string ply =
      "ply\nformat binary_little_endian 1.0\ncomment test\nelement vertex 2\n"
      "property short weird\nproperty float x\nproperty float y\n"
      "property list uchar int skipme\nproperty float z\n"
      "property float red\nproperty float green\nproperty float blue\nproperty double quality\n"
      "end_header\n" +
      body;
  const PointCloud c = io::read_scan(write_file(dir / "a.ply", ply));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.positions[1], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(c.colors[0], (Rgb{255, 128, 0}));
  EXPECT_EQ(c.attributes.at("weird"), (std::vector<double>{-3, -3}));
  EXPECT_EQ(c.attributes.at("quality"), (std::vector<double>{0.25, 1.25}));
  EXPECT_EQ(c.attributes.count("skipme"), 0u);
}

TEST(PlyReader, PolygonsAreFannedAndOtherElementsSkipped) {
  TempDir dir;
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_index\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n5 0 1 2 3 4\n0 1\n";
  const PointCloud c = io::read_scan(write_file(dir / "p.ply", ply));
  EXPECT_EQ(c.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
}

TEST(PlyReader, ObjInfoGridKeepsMissingReturns) {
  TempDir dir;
  const std::string ply =
      "ply\nformat ascii 1.0\nobj_info num_cols 2\nobj_info num_rows 2\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n"
      "0 0 1\nnan nan nan\n0 1 1\n1 1 1\n";
  io::ReadReport report;
  const PointCloud c = io::read_scan(write_file(dir / "g.ply", ply), {}, &report);
  ASSERT_TRUE(c.grid);
  EXPECT_EQ(c.size(), 3u);
  EXPECT_EQ(c.grid->pixel, (std::vector<std::int32_t>{0, 2, 3}));
  EXPECT_EQ(report.missing_returns, 1u);
}

TEST(PlyWriter, FailedWriteLeavesNoFile) {
  TempDir dir;
  PointCloud c = sample_cloud();
  c.normals.pop_back();  // inconsistent: the writer refuses before writing anything
  EXPECT_THROW(io::write_ply(dir / "bad.ply", c), Error);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// Found by fuzz_ply: a property named twice (or three times) gave one attribute two values a
// vertex, an inconsistent cloud.
TEST(PlyReader, APropertyNamedTwiceKeepsBothValues) {
  TempDir dir;
  const PointCloud c = io::read_scan(write_file(
      dir / "twice.ply",
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty float a\nproperty float a\nproperty float nx\nproperty float nx\n"
      "property float nx\nend_header\n0 0 0 1 2 7 8 9\n1 1 1 3 4 10 11 12\n"));
  c.check_consistent();
  EXPECT_EQ(c.attributes.at("a"), (std::vector<double>{1, 3}));
  EXPECT_EQ(c.attributes.at("a_2"), (std::vector<double>{2, 4}));
  // The first nx is the normal's slot (dropped without ny and nz, as before); the repeats stay.
  EXPECT_FALSE(c.has_normals());
  EXPECT_EQ(c.attributes.at("nx"), (std::vector<double>{8, 11}));
  EXPECT_EQ(c.attributes.at("nx_2"), (std::vector<double>{9, 12}));
}

// Found by fuzz_ply: a nan colour was cast to a byte (undefined); it reads as 0.
TEST(PlyReader, ANanColourIsZero) {
  TempDir dir;
  const PointCloud c = io::read_scan(
      write_file(dir / "nan.ply",
                 "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                 "property float z\nproperty float red\nproperty float green\nproperty float blue\n"
                 "end_header\n0 0 0 nan 1 0.5\n"));
  ASSERT_TRUE(c.has_colors());
  EXPECT_EQ(c.colors[0], (Rgb{0, 255, 128}));
}

}  // namespace
}  // namespace c2c
