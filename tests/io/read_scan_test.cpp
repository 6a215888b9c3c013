#include "c2c/io/read_scan.h"

#include <gtest/gtest.h>

#include "c2c/core/error.h"
#include "c2c/io/write_ply.h"
#include "test_util.h"

namespace c2c {
namespace {

using test::TempDir;
using test::write_file;

TEST(DetectFormat, ContentWinsOverAMisleadingExtension) {
  TempDir dir;
  PointCloud c;
  c.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  io::write_ply(dir / "real.ply", c);
  std::filesystem::copy_file(dir / "real.ply", dir / "named.xyz");
  io::ReadReport report;
  EXPECT_EQ(io::read_scan(dir / "named.xyz", {}, &report).size(), 3u);
  EXPECT_EQ(report.format, "ply");
}

TEST(DetectFormat, ByContentWithoutExtension) {
  TempDir dir;
  struct Case {
    std::string content;
    std::string format;
  };
  const std::vector<Case> cases = {
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n1 2 3\n",
       "ply"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
       "POINTS 1\nDATA ascii\n1 2 3\n",
       "pcd"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "off"},
      {"# comment\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj"},
      {"solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
       "endloop\nendfacet\nendsolid\n",
       "stl"},
      {"x y z\n1 2 3\n", "xyz"},
      {"1.5, 2, 3\n", "xyz"},
  };
  int i = 0;
  for (const Case& c : cases) {
    io::ReadReport report;
    io::read_scan(write_file(dir / ("scan" + std::to_string(i++)), c.content), {}, &report);
    EXPECT_EQ(report.format, c.format) << c.content;
  }
}

}  // namespace
}  // namespace c2c
