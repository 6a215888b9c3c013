// The table of malformed inputs: each case is its own test, with the error code it must give and
// words its message must contain (the file name is always one of them).
#include <gtest/gtest.h>

#include "c2c/core/error.h"
#include "c2c/io/read_scan.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/scan_stats.h"
#include "las_writer.h"
#include "test_util.h"

namespace c2c {
namespace {

struct Case {
  std::string name;
  std::string file;  // written into a fresh folder; empty name: not written (missing file)
  std::string content;
  ErrorCode code;
  std::vector<std::string> words;
};

const std::string kPlyHead =
    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
    "property float y\nproperty float z\n";

std::string floats(std::initializer_list<float> v) {
  std::string s;
  for (float f : v) s += test::bytes_of(f);
  return s;
}

// A LAS 1.2 file of three format-0 points, `cut` bytes short, its header promising `count`.
std::string las(std::uint32_t count, std::size_t cut) {
  std::string b = test::las_bytes(std::vector<test::LasPoint>(3), {});
  test::put_le(b, test::kLasLegacyCountAt, count);
  b.resize(b.size() - cut);
  return b;
}

std::vector<Case> cases() {
  return {
      {"MissingFile", "", "", ErrorCode::kFileNotFound, {"no such file"}},
      {"EmptyFile", "empty.xyz", "", ErrorCode::kFormat, {"empty"}},
      {"UnknownFormat",
       "blob.bin",
       std::string("\x01\x02\x03\x04garbage\x00\x7f", 13),
       ErrorCode::kFormat,
       {"unknown format"}},
      {"UnknownTextFormat",
       "notes",
       "hello world\nthis is not a scan\n",
       ErrorCode::kFormat,
       {"unknown format"}},
      {"TruncatedBinaryBody",
       "t.ply",
       kPlyHead + "end_header\n" + floats({1, 2, 3, 4, 5, 6, 7}),
       ErrorCode::kFormat,
       {"element vertex 2", "truncated"}},
      {"HeaderCountLargerThanBody",
       "h.ply",
       "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n0 0 0\n1 1 1\n",
       ErrorCode::kFormat,
       {"element vertex 2", "of 5"}},
      {"HugeHeaderCountOnTinyFile",
       "huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty double x\n"
       "property double y\nproperty double z\nend_header\n" +
           floats({1, 2, 3}),
       ErrorCode::kFormat,
       {"truncated"}},
      {"HugePcdCountOnTinyFile",
       "huge.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2000000000\n"
       "HEIGHT 1\nPOINTS 2000000000\nDATA binary\n" +
           floats({1, 2, 3}),
       ErrorCode::kFormat,
       {"truncated"}},
      {"LasPointsPastTheEnd",
       "t.las",
       las(3, 7),
       ErrorCode::kFormat,
       {"byte offset 227", "promises 3 points of 20 bytes, 2 fit", "truncated"}},
      {"HugeLasCountOnTinyFile",
       "huge.las",
       las(2000000000, 0),
       ErrorCode::kFormat,
       {"promises 2000000000 points", "truncated"}},
      {"NonNumericToken",
       "n.xyz",
       "1 2 3\n4 five 6\n",
       ErrorCode::kFormat,
       {"line 2", "column 2", "five"}},
      {"NanCoordinate",
       "nan.xyz",
       "1 2 3\nnan 1 2\n",
       ErrorCode::kFormat,
       {"line 2", "non-finite"}},
      {"InfCoordinate",
       "inf.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n0 0 0\n1 inf 1\n",
       ErrorCode::kFormat,
       {"element vertex 1", "non-finite"}},
      {"FaceIndexOutOfRange",
       "f.off",
       "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
       ErrorCode::kFormat,
       {"line 6", "index 3", "out of range"}},
      {"PlyFaceIndexOutOfRange",
       "f.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
       "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n",
       ErrorCode::kFormat,
       {"element face 0", "out of range"}},
      {"FaceWithTwoVertices",
       "two.obj",
       "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
       ErrorCode::kFormat,
       {"line 4", "2 vertices"}},
      {"MixedColumnCounts",
       "mixed.csv",
       "1,2,3\n4,5,6,7\n",
       ErrorCode::kFormat,
       {"line 2", "expected 3 columns", "found 4"}},
      {"UnsupportedPlyPropertyType",
       "type.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty int128 x\nend_header\n",
       ErrorCode::kFormat,
       {"line 4", "unsupported property type 'int128'"}},
      {"ZeroPoints",
       "zero.ply",
       "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n",
       ErrorCode::kInput,
       {"no points"}},
      {"OnlyComments", "c.xyz", "# nothing\n# here\n", ErrorCode::kFormat, {"no points"}},
      {"PlyFaceIndexNan",
       "fn.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
       "0 0 0\n1 0 0\n0 1 0\n3 0 1 nan\n",
       ErrorCode::kFormat,
       {"line 13", "element face 0", "'nan'", "not an integer"}},
      {"PlyVertexWithoutCoordinates",
       "noxyz.ply",  // found by fuzz_ply: the error named no element yet
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\nend_header\n1\n",
       ErrorCode::kFormat,
       {"vertex element has no x, y and z properties"}},
      {"PlyRangeGridIndexNan",
       "gn.ply",
       "ply\nformat ascii 1.0\nobj_info num_cols 2\nobj_info num_rows 1\nelement vertex 2\n"
       "property float x\nproperty float y\nproperty float z\nelement range_grid 2\n"
       "property list uchar int vertex_indices\nend_header\n0 0 1\n1 0 1\n1 0\n1 nan\n",
       ErrorCode::kFormat,
       {"line 15", "element range_grid 1", "not an integer"}},
      {"PcdCountOverflowsTheFieldSize",
       "count.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 4611686018427387904\nWIDTH 2\n"
       "HEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n",
       ErrorCode::kFormat,
       {"line 5", "bad COUNT entry"}},
      {"PcdCompressedSizeNoLzfCouldHold",
       "lzf.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 357913941\n"
       "HEIGHT 1\nPOINTS 357913941\nDATA binary_compressed\n" +
           test::bytes_of(std::uint32_t{4}) + test::bytes_of(std::uint32_t{357913941u * 12u}) +
           "abcd",
       ErrorCode::kFormat,
       {"4 compressed bytes cannot hold 4294967292"}},
      {"PcdAsciiPackedColourOutOfRange",
       "rgb.pcd",  // found by fuzz_pcd: an undefined cast
       "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT "
       "1\n"
       "POINTS 2\nDATA ascii\n0 0 1 255\n1 0 1 4.2108e+86\n",
       ErrorCode::kFormat,
       {"point 1: packed colour", "not a 4-byte unsigned integer"}},
      {"PtsCountLineHuge",
       "huge.pts",
       "1e300\n1 2 3\n",
       ErrorCode::kFormat,
       {"line 1", "'1e300' is not a point count"}},
      {"PtsCountLineInfinite",
       "inf.pts",
       "inf\n1 2 3\n",
       ErrorCode::kFormat,
       {"line 1", "'inf' is not a point count"}},
      {"OneLineOfManyNumbers",
       "long.xyz",
       [] {
         std::string s;
         for (int i = 0; i < 2000000; ++i) s += "1 ";
         return s + "\n";
       }(),
       ErrorCode::kFormat,
       {"line 1", "more than 256 values on one line"}},
      {"BinaryStlSaysSolidAndIsTruncated",
       "t.stl",
       "solid binary header" + std::string(61, ' ') + test::bytes_of(std::uint32_t{2}) +
           std::string(60, '\0'),
       ErrorCode::kFormat,
       {"binary STL of 144 bytes", "2 facets need 184", "truncated"}},
      {"BadPcdEncoding",
       "e.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
       "POINTS 1\nDATA zipped\n",
       ErrorCode::kFormat,
       {"line 9", "zipped"}},
  };
}

class MalformedInput : public ::testing::TestWithParam<Case> {};

TEST_P(MalformedInput, GivesItsErrorNamingTheFile) {
  const Case& c = GetParam();
  test::TempDir dir;
  const auto path = dir / (c.file.empty() ? "absent.ply" : c.file);
  if (!c.file.empty()) test::write_file(path, c.content);
  try {
    io::read_scan(path);
    FAIL() << "no error for " << c.name;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.code(), c.code) << msg;
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    for (const auto& w : c.words)
      EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' in: " << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, MalformedInput, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

TEST(UnusableInput, FewerPointsThanAnAlgorithmNeeds) {
  const std::vector<Eigen::Vector3d> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const KnnIndex index(pts);
  try {
    knn_graph(pts, index, {.k = 16});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInput);
    EXPECT_NE(std::string(e.what()).find("needs at least 17 points"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(compute_scan_stats(pts, index), Error);
}

TEST(UnusableInput, AllPointsIdentical) {
  const std::vector<Eigen::Vector3d> pts(100, Eigen::Vector3d(1, 2, 3));
  const KnnIndex index(pts);
  try {
    compute_scan_stats(pts, index);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInput);
    EXPECT_NE(std::string(e.what()).find("identical"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace c2c
