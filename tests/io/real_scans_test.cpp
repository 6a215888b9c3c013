// Every real scan in ../shared/data/real reads correctly: counts, bounding boxes and attributes
// spot-checked against what the files' own headers and the data README say.
#include <gtest/gtest.h>

#include "c2c/core/error.h"
#include "c2c/io/read_scan.h"
#include "test_util.h"

namespace c2c {
namespace {

void expect_box(const PointCloud& c, Eigen::Vector3d lo, Eigen::Vector3d hi, double tol) {
  const BoundingBox b = bounding_box(c.positions);
  EXPECT_LT((b.min - lo).cwiseAbs().maxCoeff(), tol) << b.min.transpose();
  EXPECT_LT((b.max - hi).cwiseAbs().maxCoeff(), tol) << b.max.transpose();
}

TEST(RealScans, CurvSurfSample) {
  C2C_REQUIRE_SHARED("real/curvsurf/sample.xyz");
  const PointCloud c = io::read_scan(shared_file);
  EXPECT_EQ(c.size(), 9664u);
  EXPECT_EQ(c.positions[0], Eigen::Vector3d(-0.429714, 0.325184, -1.1048));
  // The corners are values of the file's own text, read exactly; 1e-6 only covers the literals.
  expect_box(c, {-0.47238, -0.504542, -1.67491}, {0.934707, 0.344614, -0.838701}, 1e-6);
}

TEST(RealScans, GymBallTruncatedLastLine) {
  C2C_REQUIRE_SHARED("real/curvsurf/Gym_Ball_iPad_1.xyz");
  try {
    io::read_scan(shared_file);
    FAIL() << "the cut-off last line must be reported";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 35936"), std::string::npos) << e.what();
  }
  io::ReadOptions opt;
  opt.skip_bad_lines = true;
  io::ReadReport report;
  const PointCloud c = io::read_scan(shared_file, opt, &report);
  EXPECT_EQ(c.size(), 35935u);
  EXPECT_EQ(report.skipped_lines, 1u);
}

TEST(RealScans, MosdKinectOrganisedWithLabels) {
  C2C_REQUIRE_SHARED("real/mosd/test2.pcd");
  io::ReadReport report;
  const PointCloud c = io::read_scan(shared_file, {}, &report);
  ASSERT_TRUE(c.grid);
  EXPECT_EQ(c.grid->width, 640);
  EXPECT_EQ(c.grid->height, 480);
  EXPECT_EQ(c.size() + report.missing_returns, 640u * 480u);
  // Counted from test2.pcd (2026-12-17): 188,026 valid points, 160,049 of the table, 27,977 of
  // objects, z from 0.507 to 1.21 m. The bounds are spot checks a mixed-up field would fail.
  EXPECT_GT(c.size(), 100000u);
  ASSERT_TRUE(c.has_colors());
  const auto& label = c.attributes.at("label");
  std::size_t table = 0, objects = 0;
  for (double l : label) {
    EXPECT_GE(l, 0);
    if (l >= 1 && l <= 9) ++table;
    if (l >= 20) ++objects;
  }
  EXPECT_GT(table, c.size() / 4);
  EXPECT_GT(objects, 1000u);
  // A Kinect sees the table between about half a metre and a few metres away.
  const BoundingBox b = bounding_box(c.positions);
  EXPECT_GT(b.min.z(), 0.3);
  EXPECT_LT(b.max.z(), 5.0);
}

TEST(RealScans, EveryMosdScene) {
  C2C_REQUIRE_SHARED("real/mosd");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(shared_file)) {
    if (e.path().extension() != ".pcd") continue;
    ++files;
    const PointCloud c = io::read_scan(e.path());
    ASSERT_TRUE(c.grid) << e.path();
    EXPECT_EQ(c.attributes.count("label"), 1u);
    c.check_consistent();
  }
  EXPECT_EQ(files, 4);
}

TEST(RealScans, PclMugStereo) {
  C2C_REQUIRE_SHARED("real/pcl-mug/table_scene_mug_stereo_textured.pcd");
  io::ReadReport report;
  const PointCloud c = io::read_scan(shared_file, {}, &report);
  ASSERT_TRUE(c.grid);
  EXPECT_EQ(c.size() + report.missing_returns, 307200u);
  EXPECT_TRUE(c.has_colors());
  for (const auto& p : c.positions) ASSERT_TRUE(p.allFinite());
}

TEST(RealScans, PyRansacBoxes) {
  C2C_REQUIRE_SHARED("real/pyransac3d-boxes/caixa.ply");
  const PointCloud c = io::read_scan(shared_file);
  EXPECT_EQ(c.size(), 46370u);
  EXPECT_TRUE(c.has_colors());
  // The file's corners to 6 digits: its doubles are within 2e-7 of these (z in whole mm).
  expect_box(c, {-0.896963, -0.633279, -2.063}, {0.0223229, 0.0736543, -1.383}, 1e-6);
  for (int k = 2; k <= 8; ++k) {
    const auto p = shared_file.parent_path() / ("caixa" + std::to_string(k) + ".ply");
    // Spot check: the headers of caixa2-8 give 8,558 to 33,183 vertices.
    EXPECT_GT(io::read_scan(p).size(), 1000u) << p;
  }
}

TEST(RealScans, AbcMeshAndPoint2CadClouds) {
  C2C_REQUIRE_SHARED("cad/point2cad-abc/abc_00470.xyzc");
  // x y z surface_id: the fourth column is kept as intensity-like data.
  const PointCloud c = io::read_scan(shared_file);
  EXPECT_EQ(c.size(), 10000u);
  const PointCloud xyz = io::read_scan(shared_file.parent_path() / "abc_00470.xyz");
  EXPECT_EQ(xyz.size(), 10000u);
  const auto stl =
      test::shared_data() / "cad/abc-00000050/00000050_80d90bfdd2e74e709956122a_trimesh_000.stl";
  const PointCloud mesh = io::read_scan(stl);
  // Spot check: the STL's header counts 7,614 facets.
  EXPECT_GT(mesh.triangles.size(), 1000u);
  EXPECT_LT(mesh.size(), mesh.triangles.size() * 3);  // corners welded
}

}  // namespace
}  // namespace c2c
