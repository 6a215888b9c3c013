#include <gtest/gtest.h>

#include "c2c/core/error.h"
#include "c2c/io/read_scan.h"
#include "test_util.h"

namespace c2c {
namespace {

using test::TempDir;
using test::write_file;

const std::vector<Triangle> kQuad{{0, 1, 2}, {0, 2, 3}};

TEST(OffReader, ReadsPolygonsAndVertexColours) {
  TempDir dir;
  const PointCloud c =
      io::read_scan(write_file(dir / "q.off",
                               "COFF\n# a quad\n4 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
                               "1 1 0 0 0 255 255\n0 1 0 9 9 9 255\n4 0 1 2 3\n"));
  EXPECT_EQ(c.size(), 4u);
  EXPECT_EQ(c.triangles, kQuad);
  EXPECT_EQ(c.colors[1], (Rgb{0, 255, 0}));
}

TEST(ObjReader, EverySlashFormAndNegativeIndices) {
  TempDir dir;
  const PointCloud c = io::read_scan(write_file(
      dir / "m.obj",
      "# mesh\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\n"
      "vn 0 0 1\nvn 0 0 -1\ns off\nf 1/1/1 2/1/1 3//1\nf -4//1 -2/1/1 4\nf 1/1 3 4/1\n"));
  EXPECT_EQ(c.size(), 4u);
  EXPECT_EQ(c.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {0, 2, 3}}));
  // Vertex 4 is referenced without a normal, so per-vertex normals are incomplete: dropped.
  EXPECT_FALSE(c.has_normals());
  const PointCloud n = io::read_scan(
      write_file(dir / "n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 -1//-1\n"));
  ASSERT_TRUE(n.has_normals());
  EXPECT_EQ(n.normals[2], Eigen::Vector3d(0, 0, 1));
}

TEST(StlReader, AsciiWeldsSharedCorners) {
  TempDir dir;
  const PointCloud c = io::read_scan(write_file(
      dir / "a.stl",
      "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
      "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\n"
      "vertex 0 1 0\nendloop\nendfacet\nendsolid q\n"));
  EXPECT_EQ(c.size(), 4u);
  EXPECT_EQ(c.triangles, kQuad);
}

std::string binary_stl(const std::vector<std::array<float, 9>>& facets) {
  std::string s = "solid but actually binary";  // a binary header may start with "solid"
  s.resize(80, ' ');
  s += test::bytes_of(std::uint32_t(facets.size()));
  for (const auto& f : facets) {
    for (int k = 0; k < 3; ++k) s += test::bytes_of(0.0f);
    for (float v : f) s += test::bytes_of(v);
    s += test::bytes_of(std::uint16_t{0});
  }
  return s;
}

TEST(StlReader, BinaryEvenWhenHeaderSaysSolid) {
  TempDir dir;
  const std::string s = binary_stl({{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}});
  const PointCloud c = io::read_scan(write_file(dir / "b.stl", s));
  EXPECT_EQ(c.size(), 4u);
  EXPECT_EQ(c.triangles, kQuad);
  // A binary STL whose count promises more facets than the body holds.
  try {
    io::read_scan(write_file(dir / "t.stl", s.substr(0, s.size() - 10)));
    FAIL() << "a truncated binary STL was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_NE(std::string(e.what()).find("2 facets need 184 (truncated file"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace c2c
