#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "c2c/core/error.h"
#include "c2c/io/read_scan.h"
#include "las_writer.h"
#include "test_util.h"

namespace c2c {
namespace {

using test::LasLayout;
using test::LasPoint;
using test::LasSpec;
using test::TempDir;
using test::write_file;

const Eigen::Vector3d kScale(0.01, 0.005, 0.001);
const Eigen::Vector3d kOffset(500000, 4000000, 100);

// Three returns whose fields use the full width each format gives them (3-bit return numbers and
// 5-bit classes in formats 0-5; 4 bits, 8 bits and the scanner channel in 6-10), 16-bit colours.
std::vector<LasPoint> sample_points(bool extended) {
  std::vector<LasPoint> p(3);
  p[0].position = kOffset + Eigen::Vector3d(1.234, -5.678, 9.1011);
  p[0].classification = 2;
  p[0].point_source_id = 1;
  p[0].gps_time = 0.5;
  p[0].rgb = {0xffff, 0, 0x1234};
  p[1].position = kOffset + Eigen::Vector3d(-1000.0049, 2000.25, -0.0004);
  p[1].intensity = 65535;
  p[1].return_number = 2;
  p[1].number_of_returns = 3;
  p[1].classification = extended ? 200 : 31;
  p[1].scanner_channel = extended ? 3 : 0;
  p[1].user_data = 255;
  p[1].point_source_id = 65535;
  p[1].gps_time = 123456.789012;
  p[1].rgb = {0x8000, 0x00ff, 0xff00};
  p[2].position = kOffset + Eigen::Vector3d(0.004, 0, 2);
  p[2].intensity = 1234;
  p[2].return_number = extended ? 15 : 7;
  p[2].number_of_returns = extended ? 15 : 7;
  p[2].classification = 9;
  p[2].scanner_channel = extended ? 2 : 0;
  p[2].user_data = 17;
  p[2].point_source_id = 300;
  p[2].gps_time = -1.5e9;
  p[2].rgb = {0x0100, 0x0200, 0x0300};
  return p;
}

LasSpec spec(int format, LasLayout layout) {
  LasSpec s;
  s.format = format;
  s.layout = layout;
  s.scale = kScale;
  s.offset = kOffset;
  return s;
}

void expect_points(const PointCloud& c, const std::vector<LasPoint>& want, int format) {
  ASSERT_EQ(c.size(), want.size());
  ASSERT_EQ(c.intensities.size(), want.size());
  std::vector<std::string> names = {"classification", "number_of_returns", "point_source_id",
                                    "return_number", "user_data"};
  if (test::las_has_gps_time(format)) names.push_back("gps_time");
  if (format >= 6) names.push_back("scanner_channel");
  std::sort(names.begin(), names.end());
  std::vector<std::string> got;
  for (const auto& [name, values] : c.attributes) got.push_back(name);
  EXPECT_EQ(got, names);
  EXPECT_EQ(c.has_colors(), test::las_has_rgb(format));
  EXPECT_FALSE(c.has_normals());
  EXPECT_FALSE(c.sensor_origin);
  for (std::size_t i = 0; i < want.size(); ++i) {
    SCOPED_TRACE("point " + std::to_string(i));
    const LasPoint& w = want[i];
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(c.positions[i][k], w.position[k], kScale[k] / 2 + 1e-9) << "axis " << k;
    EXPECT_EQ(c.intensities[i], w.intensity);
    EXPECT_EQ(c.attributes.at("classification")[i], w.classification);
    EXPECT_EQ(c.attributes.at("return_number")[i], w.return_number);
    EXPECT_EQ(c.attributes.at("number_of_returns")[i], w.number_of_returns);
    EXPECT_EQ(c.attributes.at("user_data")[i], w.user_data);
    EXPECT_EQ(c.attributes.at("point_source_id")[i], w.point_source_id);
    if (test::las_has_gps_time(format)) {
      EXPECT_EQ(c.attributes.at("gps_time")[i], w.gps_time);
    }
    if (format >= 6) {
      EXPECT_EQ(c.attributes.at("scanner_channel")[i], w.scanner_channel);
    }
    if (test::las_has_rgb(format)) {  // 16-bit colours, to 8 bits
      const Rgb rgb{static_cast<std::uint8_t>(w.rgb[0] >> 8),
                    static_cast<std::uint8_t>(w.rgb[1] >> 8),
                    static_cast<std::uint8_t>(w.rgb[2] >> 8)};
      EXPECT_EQ(c.colors[i], rgb);
    }
  }
}

TEST(LasReader, RoundTripsEveryPointFormatInBothLayouts) {
  TempDir dir;
  // The reader does not tie formats to versions (writers are lax): every format in each layout.
  for (LasLayout layout : {LasLayout::k12, LasLayout::k14}) {
    for (int format = 0; format <= 10; ++format) {
      SCOPED_TRACE("format " + std::to_string(format) +
                   (layout == LasLayout::k12 ? " in 1.2" : " in 1.4"));
      const auto points = sample_points(format >= 6);
      std::string name = std::to_string(format);
      name += ".las";
      const auto path = write_file(dir / name, test::las_bytes(points, spec(format, layout)));
      io::ReadReport report;
      const PointCloud c = io::read_scan(path, {}, &report);
      EXPECT_EQ(report.format, "las");
      EXPECT_TRUE(report.warnings.empty());
      expect_points(c, points, format);
    }
  }
}

TEST(LasReader, SkipsExtraBytesAfterEachRecord) {
  TempDir dir;
  for (auto [format, layout] : {std::pair{3, LasLayout::k12}, std::pair{7, LasLayout::k14}}) {
    SCOPED_TRACE("format " + std::to_string(format));
    LasSpec s = spec(format, layout);
    s.extra_bytes = 13;
    const auto points = sample_points(format >= 6);
    expect_points(io::read_scan(write_file(dir / "extra.las", test::las_bytes(points, s))), points,
                  format);
  }
}

TEST(LasReader, ReadsNoExtendedVlrAsPoints) {
  TempDir dir;
  const auto points = sample_points(true);
  std::string bytes = test::las_bytes(points, spec(6, LasLayout::k14));
  // The EVLR after the points holds more than a point's bytes: a reader that took the points to
  // run to the end of the file would find more.
  ASSERT_GT(test::kLasEvlrPayload, test::kLasRecordSize[6]);
  expect_points(io::read_scan(write_file(dir / "evlr.las", bytes)), points, 6);
  // A count one larger than the points would reach into the EVLR: refused, not read.
  test::put_le(bytes, test::kLasCountAt, std::uint64_t{4});
  const auto path = write_file(dir / "over.las", bytes);
  try {
    io::read_scan(path);
    FAIL() << "the EVLR was read as a point";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("promises 4 points of 30 bytes, 3 fit before the extended VLRs"),
              std::string::npos)
        << msg;
  }
}

TEST(LasReader, DetectedByContentWhateverTheExtension) {
  TempDir dir;
  const auto points = sample_points(false);
  for (const char* name : {"scan.xyz", "scan"}) {
    io::ReadReport report;
    const PointCloud c = io::read_scan(
        write_file(dir / name, test::las_bytes(points, spec(3, LasLayout::k12))), {}, &report);
    EXPECT_EQ(report.format, "las") << name;
    expect_points(c, points, 3);
  }
}

TEST(LasReader, EightBitColoursAreKeptSixteenBitOnesScaled) {
  TempDir dir;
  auto points = sample_points(false);
  points[0].rgb = {255, 0, 17};
  points[1].rgb = {1, 2, 3};
  points[2].rgb = {200, 100, 50};
  const auto eight = io::read_scan(
      write_file(dir / "eight.las", test::las_bytes(points, spec(2, LasLayout::k12))));
  EXPECT_EQ(eight.colors, (std::vector<Rgb>{{255, 0, 17}, {1, 2, 3}, {200, 100, 50}}));
  // One value over 255 makes the file's colours 16-bit: every one is scaled.
  points[1].rgb[2] = 256;
  const auto sixteen = io::read_scan(
      write_file(dir / "sixteen.las", test::las_bytes(points, spec(2, LasLayout::k12))));
  EXPECT_EQ(sixteen.colors, (std::vector<Rgb>{{0, 0, 0}, {0, 0, 1}, {0, 0, 0}}));
}

void expect_laz_refused(const std::filesystem::path& path) {
  try {
    io::read_scan(path);
    FAIL() << "LAZ was read: " << path;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("compressed LAS (LAZ"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not supported yet"), std::string::npos) << msg;
    EXPECT_NE(msg.find("decompress it to a .las file"), std::string::npos) << msg;
  }
}

TEST(LasReader, RefusesLaz) {
  TempDir dir;
  const auto points = sample_points(true);
  const std::string bytes = test::las_bytes(points, spec(6, LasLayout::k14));
  std::string flagged = bytes;
  flagged[test::kLasFormatAt] = static_cast<char>(6 | 0x80);
  expect_laz_refused(write_file(dir / "flagged.las", flagged));
  expect_laz_refused(write_file(dir / "named.laz", bytes));
  LasSpec s = spec(6, LasLayout::k14);
  s.vlr_user_id = "laszip encoded";
  s.vlr_record_id = 22204;
  expect_laz_refused(write_file(dir / "vlr.las", test::las_bytes(points, s)));
}

struct Malformed {
  std::string name;
  std::function<void(std::string&)> mutate;  // of a 1.2 file of 3 points in format 0
  std::vector<std::string> words;
};

TEST(LasReader, MalformedFilesNameTheFileAndTheProblem) {
  TempDir dir;
  const std::vector<Malformed> cases = {
      {"truncated header",
       [](std::string& b) { b.resize(100); },
       {"byte offset 100", "truncated header", "at least 227"}},
      {"header size under 227",
       [](std::string& b) { test::put_le(b, test::kLasHeaderSizeAt, std::uint16_t{200}); },
       {"byte offset 94", "header size 200"}},
      {"truncated points",
       [](std::string& b) { b.resize(b.size() - 7); },
       {"byte offset 227", "promises 3 points of 20 bytes, 2 fit before the end of the file",
        "truncated"}},
      {"offset to point data past the end",
       [](std::string& b) {
         test::put_le(b, test::kLasPointOffsetAt, std::uint32_t(b.size() + 1));
       },
       {"byte offset 96", "offset to point data 288"}},
      {"offset to point data inside the header",
       [](std::string& b) { test::put_le(b, test::kLasPointOffsetAt, std::uint32_t{100}); },
       {"byte offset 96", "offset to point data 100"}},
      {"zero scale",
       [](std::string& b) { test::put_le(b, test::kLasScaleAt + 8, 0.0); },
       {"byte offset 139", "zero or non-finite y scale factor"}},
      {"non-finite coordinate",
       [](std::string& b) { test::put_le(b, test::kLasScaleAt, 1e308); },
       {"point 0: non-finite coordinate"}},
      {"version 2.0",
       [](std::string& b) {
         b[test::kLasVersionAt] = 2;
         b[test::kLasVersionAt + 1] = 0;
       },
       {"byte offset 24", "unsupported LAS version 2.0"}},
      {"version 1.5", [](std::string& b) { b[test::kLasVersionAt + 1] = 5; }, {"version 1.5"}},
      {"point format 11",
       [](std::string& b) { b[test::kLasFormatAt] = 11; },
       {"unsupported point data format 11"}},
      {"record length under the format's",
       [](std::string& b) { test::put_le(b, test::kLasRecordLengthAt, std::uint16_t{19}); },
       {"record length 19 is smaller than the 20 bytes of point data format 0"}},
  };
  for (const Malformed& c : cases) {
    SCOPED_TRACE(c.name);
    std::string bytes = test::las_bytes(sample_points(false), spec(0, LasLayout::k12));
    c.mutate(bytes);
    const auto path = write_file(dir / "bad.las", bytes);
    try {
      io::read_scan(path);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.code(), ErrorCode::kFormat) << msg;
      EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
      for (const auto& w : c.words)
        EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' in: " << msg;
    }
  }
}

}  // namespace
}  // namespace c2c
