// write_shape: every CAD format read back as written, STL by its exact size, an unknown
// extension refused without a file, and nothing left beside the committed file.
#include "c2c/export/write_shape.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "c2c/brep/faceted.h"
#include "c2c/core/error.h"
#include "cube_mesh.h"
#include "test_util.h"

namespace c2c {
namespace {

class CadRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(CadRoundTrip, SameTopologyAndVolume) {
  test::TempDir dir;
  const FacetedResult r = build_faceted(test::cube_mesh());
  const auto path = dir / ("cube" + GetParam());
  write_shape(path, r.shape);
  const ShapeSummary s = read_cad(path).summary();
  // One face per triangle; 12 triangles of 3 edges, each shared by two: 18 edges.
  EXPECT_EQ(s.faces, 12);
  EXPECT_EQ(s.edges, 18);
  EXPECT_EQ(s.solids, 1);
  EXPECT_TRUE(s.valid);
  // 2 x 3 x 4 = 24, exact for plane faces up to rounding and the reals as the file prints them.
  EXPECT_NEAR(s.volume, 24.0, 1e-6);
  // Only the committed file is left: no temporary beside it.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

INSTANTIATE_TEST_SUITE_P(Formats, CadRoundTrip, ::testing::Values(".step", ".iges", ".brep"),
                         [](const auto& info) { return info.param.substr(1); });

TEST(WriteShape, StlAndUnknownExtension) {
  test::TempDir dir;
  const FacetedResult r = build_faceted(test::cube_mesh());
  write_shape(dir / "cube.stl", r.shape);
  EXPECT_EQ(std::filesystem::file_size(dir / "cube.stl"),
            84u + 12u * 50u);  // binary: header, count, 12 facets
  EXPECT_THROW(write_shape(dir / "cube.dwg", r.shape), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "cube.dwg"));
}

}  // namespace
}  // namespace c2c
