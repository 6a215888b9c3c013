#include <gtest/gtest.h>

#include "c2c/core/error.h"
#include "c2c/io/read_scan.h"
#include "test_util.h"

namespace c2c {
namespace {

using test::TempDir;
using test::write_file;

TEST(XyzReader, ThreeColumnsWithCommentsAndBlankLines) {
  TempDir dir;
  const PointCloud c = io::read_scan(
      write_file(dir / "a.xyz", "# scan\n\n1 2 3\n// note\n4\t5\t6\r\n-7e-1 +8 9.5\n"));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.positions[2], Eigen::Vector3d(-0.7, 8, 9.5));
  EXPECT_FALSE(c.has_normals());
}

TEST(XyzReader, CsvSavedByExcelWithAByteOrderMark) {
  TempDir dir;
  const PointCloud c =
      io::read_scan(write_file(dir / "excel.csv", "\xEF\xBB\xBFx,y,z\r\n1,2,3\r\n4,5,6\r\n"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.positions[1], Eigen::Vector3d(4, 5, 6));
}

TEST(XyzReader, SemicolonColumnsWithDecimalCommas) {
  TempDir dir;
  const PointCloud c = io::read_scan(write_file(dir / "de.csv", "1,5;2,5;0,5\n-3;4,25;1e-1\n"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.positions[0], Eigen::Vector3d(1.5, 2.5, 0.5));
  EXPECT_EQ(c.positions[1], Eigen::Vector3d(-3, 4.25, 0.1));
  EXPECT_FALSE(c.has_colors());
}

TEST(XyzReader, SixColumnsAreNormalsWhenUnitLength) {
  TempDir dir;
  const PointCloud c = io::read_scan(write_file(dir / "n.xyz", "0 0 0 0 0 1\n1 0 0 0.6 0.8 0\n"));
  ASSERT_TRUE(c.has_normals());
  EXPECT_FALSE(c.has_colors());
  EXPECT_EQ(c.normals[1], Eigen::Vector3d(0.6, 0.8, 0));
}

TEST(XyzReader, SixColumnsAreColoursWhenBytes) {
  TempDir dir;
  const PointCloud c = io::read_scan(write_file(dir / "c.txt", "0 0 0 255 0 10\n1 0 0 3 4 5\n"));
  ASSERT_TRUE(c.has_colors());
  EXPECT_FALSE(c.has_normals());
  EXPECT_EQ(c.colors[0], (Rgb{255, 0, 10}));
}

TEST(XyzReader, FourColumnsCarryIntensity) {
  TempDir dir;
  const PointCloud c = io::read_scan(write_file(dir / "i.xyz", "0 0 0 0.25\n1 0 0 0.5\n"));
  ASSERT_TRUE(c.has_intensities());
  EXPECT_FLOAT_EQ(c.intensities[1], 0.5f);
}

TEST(XyzReader, SevenColumnsRgbThenIntensity) {
  TempDir dir;
  const PointCloud c =
      io::read_scan(write_file(dir / "s.xyz", "0 0 0 10 20 30 -0.5\n1 1 1 1 2 3 0.5\n"));
  ASSERT_TRUE(c.has_colors() && c.has_intensities());
  EXPECT_EQ(c.colors[0], (Rgb{10, 20, 30}));
  EXPECT_FLOAT_EQ(c.intensities[0], -0.5f);
}

TEST(XyzReader, PtsCountLineAndIntensityBeforeColour) {
  TempDir dir;
  const PointCloud c =
      io::read_scan(write_file(dir / "scan.pts", "2\n0 0 0 -1200 10 20 30\n1 2 3 15 1 2 3\n"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FLOAT_EQ(c.intensities[0], -1200.f);
  EXPECT_EQ(c.colors[1], (Rgb{1, 2, 3}));
}

TEST(XyzReader, PtsCountMustMatch) {
  TempDir dir;
  EXPECT_THROW(io::read_scan(write_file(dir / "scan.pts", "3\n0 0 0\n1 2 3\n")), Error);
}

TEST(XyzReader, CsvWithHeaderNamesColumns) {
  TempDir dir;
  const PointCloud c = io::read_scan(
      write_file(dir / "h.csv", "Z,X,Y,nx,ny,nz,label\n3,1,2,0,0,1,7\n6,4,5,1,0,0,8\n"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.positions[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(c.normals[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(c.attributes.at("label"), (std::vector<double>{7, 8}));
}

TEST(XyzReader, TruncatedLastLineFailsWithItsLineThenCanBeSkipped) {
  TempDir dir;
  const auto f = write_file(dir / "t.xyz", "1 2 3\n4 5 6\n7 8");
  try {
    io::read_scan(f);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cut off"), std::string::npos) << e.what();
  }
  io::ReadOptions opt;
  opt.skip_bad_lines = true;
  io::ReadReport report;
  const PointCloud c = io::read_scan(f, opt, &report);
  EXPECT_EQ(c.size(), 2u);
  EXPECT_EQ(report.skipped_lines, 1u);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("line 3"), std::string::npos);
}

TEST(XyzReader, GridOptionKeepsStructureWithMissingReturns) {
  TempDir dir;
  io::ReadOptions opt;
  opt.grid = io::GridSize{3, 2};
  io::ReadReport report;
  const PointCloud c = io::read_scan(
      write_file(dir / "g.pts", "0 0 1\nnan nan nan\n2 0 1\n0 1 1\n0 0 0\n2 1 1\n"), opt, &report);
  ASSERT_TRUE(c.grid);
  EXPECT_EQ(c.size(), 4u);
  EXPECT_EQ(c.grid->pixel, (std::vector<std::int32_t>{0, 2, 3, 5}));
  EXPECT_EQ(report.missing_returns, 2u);
  opt.grid = io::GridSize{4, 2};
  EXPECT_THROW(io::read_scan(dir / "g.pts", opt), Error);
}

}  // namespace
}  // namespace c2c
