// A test-only LAS writer, independent of the reader: the 1.2 layout (a 227-byte header, no VLRs)
// and the 1.4 layout (a 375-byte header, one VLR before the points and one EVLR after them, the
// 64-bit point count with a legacy count of 0), in any point data record format 0 to 10, with
// a chosen scale and offset. Fields the reader does not keep (scan angle, NIR, waveform packets,
// extra bytes) are filled with junk and the flag bits around the kept ones are set, so that a
// reader that reads or masks wrongly shows it.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace c2c::test {

struct LasPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::uint16_t intensity = 0;
  int return_number = 1;      // 3 bits in formats 0-5, 4 bits in 6-10
  int number_of_returns = 1;  // likewise
  int classification = 0;     // 5 bits in formats 0-5, 8 bits in 6-10
  int scanner_channel = 0;    // formats 6-10: 2 bits
  std::uint8_t user_data = 0;
  std::uint16_t point_source_id = 0;
  double gps_time = 0;                    // formats 1, 3-10
  std::array<std::uint16_t, 3> rgb = {};  // formats 2, 3, 5, 7, 8, 10
};

enum class LasLayout { k12, k14 };

struct LasSpec {
  int format = 0;
  LasLayout layout = LasLayout::k12;
  Eigen::Vector3d scale{0.001, 0.001, 0.001};
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::size_t extra_bytes = 0;                  // after each record, within its record length
  std::string vlr_user_id = "LASF_Projection";  // the 1.4 layout's VLR
  std::uint16_t vlr_record_id = 2112;           // (OGC WKT)
};

// Where the public header block keeps some fields, for tests that break a file.
inline constexpr std::size_t kLasVersionAt = 24, kLasHeaderSizeAt = 94, kLasPointOffsetAt = 96,
                             kLasFormatAt = 104, kLasRecordLengthAt = 105, kLasLegacyCountAt = 107,
                             kLasScaleAt = 131, kLasCountAt = 247;
inline constexpr std::array<std::size_t, 11> kLasRecordSize = {20, 28, 26, 34, 57, 63,
                                                               30, 36, 38, 59, 67};
inline constexpr std::size_t kLasEvlrPayload = 200;  // junk bytes: points, if read as points

inline bool las_has_gps_time(int format) { return format != 0 && format != 2; }
inline bool las_has_rgb(int format) {
  return format == 2 || format == 3 || format == 5 || format == 7 || format == 8 || format == 10;
}

// Writes v little endian over the bytes at `at`, which must exist.
template <typename T>
void put_le(std::string& bytes, std::size_t at, T v) {
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(raw, raw + sizeof(T));
  std::memcpy(bytes.data() + at, raw, sizeof(T));
}

inline std::string las_record(const LasPoint& p, const LasSpec& s) {
  std::string r(kLasRecordSize[s.format] + s.extra_bytes, '\x5a');
  for (int k = 0; k < 3; ++k)
    put_le(r, 4 * k,
           static_cast<std::int32_t>(std::llround((p.position[k] - s.offset[k]) / s.scale[k])));
  put_le(r, 12, p.intensity);
  if (s.format >= 6) {
    put_le(r, 14, static_cast<std::uint8_t>(p.return_number | (p.number_of_returns << 4)));
    // classification flags (bits 0-3), scan direction and edge of flight line (6, 7) all set
    put_le(r, 15, static_cast<std::uint8_t>(0xcf | (p.scanner_channel << 4)));
    put_le(r, 16, static_cast<std::uint8_t>(p.classification));
    put_le(r, 20, p.point_source_id);
    put_le(r, 22, p.gps_time);
  } else {
    // scan direction and edge of flight line (bits 6, 7) set
    put_le(r, 14, static_cast<std::uint8_t>(0xc0 | p.return_number | (p.number_of_returns << 3)));
    // synthetic, key-point and withheld (bits 5-7) set
    put_le(r, 15, static_cast<std::uint8_t>(0xe0 | p.classification));
    put_le(r, 18, p.point_source_id);
    if (las_has_gps_time(s.format)) put_le(r, 20, p.gps_time);
  }
  put_le(r, 17, p.user_data);
  if (las_has_rgb(s.format)) {
    const std::size_t at = s.format == 2 ? 20 : s.format <= 5 ? 28 : 30;
    for (int c = 0; c < 3; ++c) put_le(r, at + 2 * c, p.rgb[c]);
  }
  return r;
}

// A (E)VLR: its header (54 bytes, or 60 with the 8-byte length of an EVLR) and its payload.
inline std::string las_vlr(const std::string& user_id, std::uint16_t record_id,
                           const std::string& payload, bool extended) {
  std::string v(extended ? 60 : 54, '\0');
  v.replace(2, std::min<std::size_t>(user_id.size(), 16), user_id, 0, 16);
  put_le(v, 18, record_id);
  if (extended)
    put_le(v, 20, static_cast<std::uint64_t>(payload.size()));
  else
    put_le(v, 20, static_cast<std::uint16_t>(payload.size()));
  v.replace(extended ? 28 : 22, 9, "test only");
  return v + payload;
}

inline std::string las_bytes(const std::vector<LasPoint>& points, const LasSpec& s) {
  const bool v14 = s.layout == LasLayout::k14;
  const std::size_t header_size = v14 ? 375 : 227;
  const std::size_t record_length = kLasRecordSize[s.format] + s.extra_bytes;
  const std::string vlr =
      v14 ? las_vlr(s.vlr_user_id, s.vlr_record_id, "GEOGCS[\"test\"]", false) : "";
  std::string h(header_size, '\0');
  h.replace(0, 4, "LASF");
  h[kLasVersionAt] = 1;
  h[kLasVersionAt + 1] = v14 ? 4 : 2;
  h.replace(26, 8, "c2c test");
  h.replace(58, 12, "las_writer.h");
  put_le(h, kLasHeaderSizeAt, static_cast<std::uint16_t>(header_size));
  put_le(h, kLasPointOffsetAt, static_cast<std::uint32_t>(header_size + vlr.size()));
  put_le(h, 100, static_cast<std::uint32_t>(v14 ? 1 : 0));  // VLRs
  h[kLasFormatAt] = static_cast<char>(s.format);
  put_le(h, kLasRecordLengthAt, static_cast<std::uint16_t>(record_length));
  put_le(h, kLasLegacyCountAt, static_cast<std::uint32_t>(v14 ? 0 : points.size()));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const LasPoint& p : points) {
    lo = lo.cwiseMin(p.position);
    hi = hi.cwiseMax(p.position);
  }
  for (int k = 0; k < 3; ++k) {
    put_le(h, kLasScaleAt + 8 * k, s.scale[k]);
    put_le(h, 155 + 8 * k, s.offset[k]);
    put_le(h, 179 + 16 * k, points.empty() ? 0.0 : hi[k]);
    put_le(h, 187 + 16 * k, points.empty() ? 0.0 : lo[k]);
  }
  std::string body;
  for (const LasPoint& p : points) body += las_record(p, s);
  if (!v14) return h + body;
  put_le(h, 235, static_cast<std::uint64_t>(header_size + vlr.size() + body.size()));  // EVLRs
  put_le(h, 243, std::uint32_t{1});
  put_le(h, kLasCountAt, static_cast<std::uint64_t>(points.size()));
  return h + vlr + body + las_vlr("c2c test", 1, std::string(kLasEvlrPayload, '\x5a'), true);
}

}  // namespace c2c::test
