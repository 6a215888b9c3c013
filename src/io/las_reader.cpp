// LAS 1.0 to 1.4 reader (the ASPRS lidar exchange format), point data record formats 0 to 10.
// Each point keeps its position, intensity, colour (formats with RGB) and, as attributes, its
// classification, return number and count, scanner channel (formats 6 to 10), GPS time, user
// data and point source id. Scan angles, NIR, waveform packets and the (E)VLRs are skipped.
// Compressed LAS (LAZ) is refused with a message saying how to decompress it.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "c2c/core/error.h"
#include "c2c/io/formats.h"
#include "cloud_edit.h"
#include "file_buffer.h"
#include "scalar_type.h"

namespace c2c::io {

namespace {

// Bytes of one record of point data formats 0 to 10; a file's record length may be larger.
constexpr std::array<std::size_t, 11> kRecordSize = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
constexpr std::size_t kMinHeaderSize = 227;  // LAS 1.0 to 1.2; 1.3 adds 8 bytes, 1.4 140 more
constexpr std::size_t kHeader14Size = 375;
constexpr std::size_t kVlrHeaderSize = 54;
constexpr std::uint16_t kLaszipRecordId = 22204;

// Where the public header block keeps the fields read here.
constexpr std::size_t kVersionAt = 24, kHeaderSizeAt = 94, kPointOffsetAt = 96, kVlrCountAt = 100,
                      kFormatAt = 104, kRecordLengthAt = 105, kLegacyCountAt = 107, kScaleAt = 131,
                      kOffsetAt = 155, kEvlrStartAt = 235, kEvlrCountAt = 243, kCountAt = 247;

template <typename T>
T get(std::string_view data, std::uint64_t offset) {
  return detail::load_le<T>(data.data() + offset);
}

[[noreturn]] void fail_at(const std::filesystem::path& path, std::uint64_t offset,
                          const std::string& problem) {
  throw Error(ErrorCode::kFormat,
              path.string() + ": byte offset " + std::to_string(offset) + ": " + problem);
}

[[noreturn]] void refuse_laz(const std::filesystem::path& path, const std::string& sign) {
  throw Error(ErrorCode::kFormat,
              path.string() + ": compressed LAS (LAZ: " + sign +
                  ") is not supported yet; decompress it to a .las file first, e.g. with "
                  "'laszip -i IN.laz -o OUT.las', las2las or 'pdal translate IN.laz OUT.las'");
}

struct Header {
  int format = 0;
  std::uint64_t point_offset = 0;
  std::size_t record_length = 0;
  std::uint64_t points = 0;
  Eigen::Vector3d scale, offset;
};

// LASzip's mark among the VLRs: user id "laszip encoded", record id 22204. The walk stops at the
// point data: a VLR count larger than the VLRs there is not an error.
bool has_laszip_vlr(std::string_view data, std::size_t header_size, std::uint64_t point_offset,
                    std::uint32_t vlr_count) {
  std::uint64_t pos = header_size;
  for (std::uint32_t i = 0; i < vlr_count && pos + kVlrHeaderSize <= point_offset; ++i) {
    std::string_view user = data.substr(pos + 2, 16);
    user = user.substr(0, user.find('\0'));
    if (user == "laszip encoded" && get<std::uint16_t>(data, pos + 18) == kLaszipRecordId)
      return true;
    pos += kVlrHeaderSize + get<std::uint16_t>(data, pos + 20);
  }
  return false;
}

// The point count, checked against the bytes between the point data's start and its end: the
// first extended VLR (LAS 1.4) when there is one inside the file, else the end of the file.
std::uint64_t point_count(const std::filesystem::path& path, std::string_view data, const Header& h,
                          bool las14, ReadReport& report) {
  const std::uint32_t legacy = get<std::uint32_t>(data, kLegacyCountAt);
  std::uint64_t points = legacy;
  std::uint64_t end = data.size();
  std::string end_name = "the end of the file";
  if (las14) {
    const auto count = get<std::uint64_t>(data, kCountAt);
    if (legacy == 0)
      points = count;
    else if (count != legacy)
      detail::add_warning(report, path.string() + ": the legacy point count " +
                                      std::to_string(legacy) + " differs from the 64-bit count " +
                                      std::to_string(count) + ": read " + std::to_string(legacy));
    const auto evlr_start = get<std::uint64_t>(data, kEvlrStartAt);
    if (get<std::uint32_t>(data, kEvlrCountAt) > 0 && evlr_start != 0) {
      if (evlr_start < h.point_offset)
        fail_at(path, kEvlrStartAt,
                "the extended VLRs start at byte " + std::to_string(evlr_start) +
                    ", before the point data at " + std::to_string(h.point_offset));
      if (evlr_start < end) {
        end = evlr_start;
        end_name = "the extended VLRs at byte " + std::to_string(evlr_start);
      }
    }
  }
  const std::uint64_t fit = (end - h.point_offset) / h.record_length;
  if (points > fit)
    fail_at(path, h.point_offset,
            "the header promises " + std::to_string(points) + " points of " +
                std::to_string(h.record_length) + " bytes, " + std::to_string(fit) +
                " fit before " + end_name + " (truncated file?)");
  if (points > std::uint64_t(std::numeric_limits<PointId>::max()))
    throw_format_error(path, 0, "more points than cloud2cad supports (2^31 - 1)");
  return points;
}

Header parse_header(const std::filesystem::path& path, std::string_view data, ReadReport& report) {
  if (!data.starts_with("LASF")) throw_format_error(path, 0, "not a LAS file (no LASF signature)");
  if (data.size() < kMinHeaderSize)
    fail_at(path, data.size(),
            "truncated header: the file ends after " + std::to_string(data.size()) +
                " bytes, a LAS header takes at least " + std::to_string(kMinHeaderSize));
  const int major = static_cast<std::uint8_t>(data[kVersionAt]);
  const int minor = static_cast<std::uint8_t>(data[kVersionAt + 1]);
  if (major != 1 || minor > 4)
    fail_at(path, kVersionAt,
            "unsupported LAS version " + std::to_string(major) + "." + std::to_string(minor) +
                " (1.0 to 1.4 are read)");
  const std::size_t header_size = get<std::uint16_t>(data, kHeaderSizeAt);
  if (header_size < kMinHeaderSize)
    fail_at(path, kHeaderSizeAt,
            "header size " + std::to_string(header_size) + " is under the " +
                std::to_string(kMinHeaderSize) + " bytes of a LAS header");
  if (header_size > data.size())
    fail_at(path, kHeaderSizeAt,
            "truncated header: header size " + std::to_string(header_size) + ", the file has " +
                std::to_string(data.size()) + " bytes");
  const unsigned raw_format = static_cast<std::uint8_t>(data[kFormatAt]);
  if (raw_format & 0xC0)  // LASzip sets bit 7 (and bit 6 in some versions)
    refuse_laz(path,
               "point data format " + std::to_string(raw_format) + " has the compression bit set");
  Header h;
  h.point_offset = get<std::uint32_t>(data, kPointOffsetAt);
  if (h.point_offset < header_size || h.point_offset > data.size())
    fail_at(path, kPointOffsetAt,
            "offset to point data " + std::to_string(h.point_offset) +
                " is not between the end of the " + std::to_string(header_size) +
                "-byte header and the end of the " + std::to_string(data.size()) + "-byte file");
  if (has_laszip_vlr(data, header_size, h.point_offset, get<std::uint32_t>(data, kVlrCountAt)))
    refuse_laz(path, "a 'laszip encoded' VLR");
  h.format = static_cast<int>(raw_format);
  if (h.format > 10)
    fail_at(path, kFormatAt,
            "unsupported point data format " + std::to_string(h.format) + " (0 to 10 are read)");
  h.record_length = get<std::uint16_t>(data, kRecordLengthAt);
  if (h.record_length < kRecordSize[h.format])
    fail_at(path, kRecordLengthAt,
            "point record length " + std::to_string(h.record_length) + " is smaller than the " +
                std::to_string(kRecordSize[h.format]) + " bytes of point data format " +
                std::to_string(h.format));
  for (int k = 0; k < 3; ++k) {
    const char axis[] = {static_cast<char>('x' + k), '\0'};
    h.scale[k] = get<double>(data, kScaleAt + 8 * k);
    h.offset[k] = get<double>(data, kOffsetAt + 8 * k);
    if (h.scale[k] == 0 || !std::isfinite(h.scale[k]))
      fail_at(path, kScaleAt + 8 * k, std::string("zero or non-finite ") + axis + " scale factor");
    if (!std::isfinite(h.offset[k]))
      fail_at(path, kOffsetAt + 8 * k, std::string("non-finite ") + axis + " offset");
  }
  h.points = point_count(path, data, h, minor >= 4 && header_size >= kHeader14Size, report);
  return h;
}

// Where a point data record format keeps the fields that move between formats (0: absent).
struct RecordLayout {
  bool extended = false;  // formats 6 to 10: 4-bit return numbers, 8-bit classes, channels
  std::size_t gps_time = 0;
  std::size_t rgb = 0;
};

RecordLayout record_layout(int format) {
  constexpr std::array<std::size_t, 11> kGpsTime = {0, 20, 0, 20, 20, 20, 22, 22, 22, 22, 22};
  constexpr std::array<std::size_t, 11> kRgb = {0, 0, 20, 28, 0, 28, 0, 30, 30, 0, 30};
  return {format >= 6, kGpsTime[format], kRgb[format]};
}

PointCloud read_points(const std::filesystem::path& path, std::string_view data, const Header& h) {
  const RecordLayout layout = record_layout(h.format);
  const auto n = static_cast<std::size_t>(h.points);
  PointCloud cloud;
  cloud.positions.resize(n);
  cloud.intensities.resize(n);
  auto attribute = [&](const char* name) -> std::vector<double>& {
    auto& v = cloud.attributes[name];
    v.resize(n);
    return v;
  };
  auto& classification = attribute("classification");
  auto& return_number = attribute("return_number");
  auto& number_of_returns = attribute("number_of_returns");
  auto& user_data = attribute("user_data");
  auto& point_source_id = attribute("point_source_id");
  std::vector<double>* channel = layout.extended ? &attribute("scanner_channel") : nullptr;
  std::vector<double>* gps_time = layout.gps_time ? &attribute("gps_time") : nullptr;
  std::vector<std::array<std::uint16_t, 3>> rgb(layout.rgb ? n : 0);
  std::uint16_t rgb_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t at = h.point_offset + std::uint64_t(i) * h.record_length;
    const char* r = data.data() + at;
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k)
      p[k] = detail::load_le<std::int32_t>(r + 4 * k) * h.scale[k] + h.offset[k];
    if (!p.allFinite()) fail_at(path, at, "point " + std::to_string(i) + ": non-finite coordinate");
    cloud.positions[i] = p;
    cloud.intensities[i] = detail::load_le<std::uint16_t>(r + 12);
    const auto returns = static_cast<std::uint8_t>(r[14]);
    const auto flags = static_cast<std::uint8_t>(r[15]);
    if (layout.extended) {
      return_number[i] = returns & 0x0f;
      number_of_returns[i] = returns >> 4;
      (*channel)[i] = (flags >> 4) & 0x03;
      classification[i] = static_cast<std::uint8_t>(r[16]);
      point_source_id[i] = detail::load_le<std::uint16_t>(r + 20);
    } else {
      return_number[i] = returns & 0x07;
      number_of_returns[i] = (returns >> 3) & 0x07;
      classification[i] = flags & 0x1f;
      point_source_id[i] = detail::load_le<std::uint16_t>(r + 18);
    }
    user_data[i] = static_cast<std::uint8_t>(r[17]);
    if (gps_time) (*gps_time)[i] = detail::load_le<double>(r + layout.gps_time);
    if (layout.rgb)
      for (int c = 0; c < 3; ++c) {
        rgb[i][c] = detail::load_le<std::uint16_t>(r + layout.rgb + 2 * c);
        rgb_max = std::max(rgb_max, rgb[i][c]);
      }
  }
  if (layout.rgb) {
    // LAS colours are 16-bit, but some writers store 8-bit values: kept when none exceeds 255.
    const int shift = rgb_max > 255 ? 8 : 0;
    cloud.colors.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c)
        cloud.colors[i][c] = static_cast<std::uint8_t>(rgb[i][c] >> shift);
  }
  return cloud;
}

}  // namespace

PointCloud parse_las(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report) {
  report.format = "las";
  if (detail::lower(path.extension().string()) == ".laz") refuse_laz(path, "a .laz file");
  PointCloud cloud = read_points(path, data, parse_header(path, data, report));
  if (options.grid) detail::apply_grid(cloud, *options.grid, path, report);
  return cloud;
}

}  // namespace c2c::io
