// PCD v0.7 reader (the Point Cloud Library's format, also written by ROS tools).
#include <lzf.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "c2c/core/error.h"
#include "c2c/io/formats.h"
#include "cloud_edit.h"
#include "file_buffer.h"
#include "scalar_type.h"

namespace c2c::io {

using detail::Scalar;

namespace {

struct Field {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t count = 1;
  Scalar scalar = Scalar::kF32;
  std::size_t offset = 0;  // within one point (ascii: index of its first value)
};

struct Header {
  std::vector<Field> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  std::string data;
  std::size_t body_offset = 0;
  std::int64_t body_line = 0;
  std::size_t point_step = 0;
  std::size_t values_per_point = 0;
  std::array<double, 7> viewpoint{0, 0, 0, 1, 0, 0, 0};
};

constexpr std::int64_t kMaxFieldCount = 1 << 16;
constexpr std::uint64_t kMaxSide = (std::uint64_t(1) << 31) - 1;
constexpr std::size_t kMaxPointBytes = std::size_t(1) << 24;  // what one point's fields may take
// LZF expands at most about 88 times (a 3-byte back reference copies 264)
constexpr std::uint64_t kLzfMaxRatio = 88;

std::optional<Scalar> pcd_scalar(char type, std::size_t size) {
  if (type == 'F' && size == 4) return Scalar::kF32;
  if (type == 'F' && size == 8) return Scalar::kF64;
  if (type == 'I' && size == 1) return Scalar::kI8;
  if (type == 'I' && size == 2) return Scalar::kI16;
  if (type == 'I' && size == 4) return Scalar::kI32;
  if (type == 'U' && size == 1) return Scalar::kU8;
  if (type == 'U' && size == 2) return Scalar::kU16;
  if (type == 'U' && size == 4) return Scalar::kU32;
  return std::nullopt;
}

Header parse_header(const std::filesystem::path& path, std::string_view data) {
  detail::LineCursor lines(data);
  Header h;
  std::vector<std::string> names;
  std::vector<std::size_t> sizes, counts;
  std::vector<char> types;
  bool have_width = false, have_points = false;
  while (auto line = lines.next()) {
    std::string_view rest = *line;
    const std::string_view key = detail::next_token(rest);
    auto fail = [&](const std::string& what) { throw_format_error(path, lines.line(), what); };
    auto uint_value = [&]() {
      auto v = detail::parse_int(detail::next_token(rest));
      if (!v || *v < 0) fail("expected a non-negative integer after " + std::string(key));
      return static_cast<std::uint64_t>(*v);
    };
    if (key.empty() || key.front() == '#') continue;
    if (key == "VERSION") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      for (auto t = detail::next_token(rest); !t.empty(); t = detail::next_token(rest))
        names.emplace_back(t);
    } else if (key == "SIZE") {
      for (auto t = detail::next_token(rest); !t.empty(); t = detail::next_token(rest)) {
        auto v = detail::parse_int(t);
        if (!v || *v <= 0) fail("bad SIZE entry '" + std::string(t) + "'");
        sizes.push_back(static_cast<std::size_t>(*v));
      }
    } else if (key == "TYPE") {
      for (auto t = detail::next_token(rest); !t.empty(); t = detail::next_token(rest)) {
        if (t.size() != 1) fail("bad TYPE entry '" + std::string(t) + "'");
        types.push_back(t[0]);
      }
    } else if (key == "COUNT") {
      for (auto t = detail::next_token(rest); !t.empty(); t = detail::next_token(rest)) {
        auto v = detail::parse_int(t);
        // A field of a point holds a handful of values (FPFH descriptors: 33, VFH: 308).
        if (!v || *v <= 0 || *v > kMaxFieldCount) fail("bad COUNT entry '" + std::string(t) + "'");
        counts.push_back(static_cast<std::size_t>(*v));
      }
    } else if (key == "WIDTH") {
      h.width = uint_value();
      have_width = true;
    } else if (key == "HEIGHT") {
      h.height = uint_value();
    } else if (key == "POINTS") {
      h.points = uint_value();
      have_points = true;
    } else if (key == "VIEWPOINT") {
      for (double& v : h.viewpoint) {
        auto d = detail::parse_double(detail::next_token(rest));
        if (!d) fail("VIEWPOINT needs 7 numbers");
        v = *d;
      }
    } else if (key == "DATA") {
      h.data = std::string(detail::next_token(rest));
      h.body_offset = lines.offset();
      h.body_line = lines.line() + 1;
      if (names.empty()) fail("header has no FIELDS line");
      if (sizes.size() != names.size() || types.size() != names.size())
        fail("FIELDS, SIZE and TYPE have different lengths");
      if (counts.empty()) counts.assign(names.size(), 1);
      if (counts.size() != names.size()) fail("COUNT and FIELDS have different lengths");
      if (!have_width) fail("header has no WIDTH line");
      if (h.width > kMaxSide || h.height > kMaxSide)
        fail("WIDTH x HEIGHT (" + std::to_string(h.width) + " x " + std::to_string(h.height) +
             ") is more points than cloud2cad supports (2^31 - 1)");
      if (!have_points) h.points = h.width * h.height;
      if (h.width * h.height != h.points)
        fail("WIDTH x HEIGHT (" + std::to_string(h.width) + " x " + std::to_string(h.height) +
             ") differs from POINTS " + std::to_string(h.points));
      for (std::size_t i = 0; i < names.size(); ++i) {
        Field f{names[i], sizes[i], types[i], counts[i]};
        auto s = pcd_scalar(f.type, f.size);
        if (!s)
          fail("unsupported field type " + std::string(1, f.type) + std::to_string(f.size) +
               " for field " + f.name);
        f.scalar = *s;
        f.offset = h.point_step;
        h.point_step += f.size * f.count;
        if (h.point_step > kMaxPointBytes) fail("the fields of one point take over 16 MiB");
        h.values_per_point += f.count;
        h.fields.push_back(std::move(f));
      }
      if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
        fail("unknown DATA encoding '" + h.data + "'");
      return h;
    } else {
      fail("unknown header keyword '" + std::string(key) + "'");
    }
  }
  throw_format_error(path, 0, "header has no DATA line");
}

// The byte layout of one binary point set: `stride` between points of one field, field offsets.
struct Layout {
  const char* base = nullptr;
  bool soa = false;  // binary_compressed stores each field for all points contiguously
  std::size_t points = 0;
  std::size_t point_step = 0;
  const char* at(const Field& f, std::size_t i, std::size_t c) const {
    if (soa) return base + f.offset * points + (i * f.count + c) * f.size;
    return base + i * point_step + f.offset + c * f.size;
  }
};

int find_field(const Header& h, std::initializer_list<const char*> names) {
  for (std::size_t i = 0; i < h.fields.size(); ++i)
    for (const char* n : names)
      if (h.fields[i].name == n) return static_cast<int>(i);
  return -1;
}

// An ascii body: every point's values as doubles, point after point.
std::vector<double> read_ascii_body(const std::filesystem::path& path, std::string_view body,
                                    const Header& h, std::size_t n) {
  std::vector<double> ascii_values;
  ascii_values.reserve(detail::safe_reserve(std::uint64_t(n) * h.values_per_point, body.size(), 2));
  detail::LineCursor lines(body);
  std::size_t read = 0;
  while (read < n) {
    auto line = lines.next();
    const std::int64_t line_no = h.body_line + lines.line() - 1;
    if (!line)
      throw_format_error(path, 0,
                         "body ends after " + std::to_string(read) + " of " + std::to_string(n) +
                             " points (truncated file, or a "
                             "POINTS count larger than the body)");
    std::string_view rest = *line;
    if (std::string_view probe = rest; detail::next_token(probe).empty()) continue;
    for (std::size_t k = 0; k < h.values_per_point; ++k) {
      const std::string_view tok = detail::next_token(rest);
      if (tok.empty())
        throw_format_error(path, line_no,
                           "expected " + std::to_string(h.values_per_point) + " values, found " +
                               std::to_string(k));
      auto v = detail::parse_double(tok);
      if (!v) {
        const std::string t = detail::lower(tok);
        if (t == "nan" || t == "-nan")
          v = std::numeric_limits<double>::quiet_NaN();
        else
          throw_format_error(path, line_no, "non-numeric value '" + std::string(tok) + "'");
      }
      ascii_values.push_back(*v);
    }
    ++read;
  }
  return ascii_values;
}

// A binary_compressed body (LZF), decompressed: the fields one after another (structure of
// arrays), sizes checked against the header and the file before anything is allocated.
std::string decompress_body(const std::filesystem::path& path, std::string_view body,
                            const Header& h, std::size_t n) {
  std::string decompressed;
  if (body.size() < 8) throw_format_error(path, 0, "binary_compressed body is truncated");
  const auto csize = detail::load_le<std::uint32_t>(body.data());
  const auto usize = detail::load_le<std::uint32_t>(body.data() + 4);
  if (std::uint64_t(usize) != std::uint64_t(n) * h.point_step)
    throw_format_error(path, 0,
                       "binary_compressed: uncompressed size " + std::to_string(usize) +
                           " does not match " + std::to_string(n) + " points of " +
                           std::to_string(h.point_step) + " bytes");
  if (csize > body.size() - 8)
    throw_format_error(path, 0,
                       "binary_compressed: compressed size " + std::to_string(csize) +
                           " exceeds the file (truncated file?)");
  if (usize > kLzfMaxRatio * std::uint64_t(csize) + 64)
    throw_format_error(path, 0,
                       "binary_compressed: " + std::to_string(csize) +
                           " compressed bytes cannot hold " + std::to_string(usize) +
                           " (LZF expands at most " + std::to_string(kLzfMaxRatio) + " times)");
  decompressed.resize(usize);
  if (usize > 0) {
    const unsigned got = lzf_decompress(body.data() + 8, csize, decompressed.data(), usize);
    if (got != usize) throw_format_error(path, 0, "binary_compressed: LZF data is corrupt");
  }
  return decompressed;
}

}  // namespace

PointCloud parse_pcd(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report) {
  report.format = "pcd";
  const Header h = parse_header(path, data);
  if (h.points > std::uint64_t(std::numeric_limits<PointId>::max()))
    throw_format_error(path, 0, "more points than cloud2cad supports (2^31 - 1)");
  const std::size_t n = static_cast<std::size_t>(h.points);
  const int fx = find_field(h, {"x"}), fy = find_field(h, {"y"}), fz = find_field(h, {"z"});
  if (fx < 0 || fy < 0 || fz < 0) throw_format_error(path, 0, "FIELDS has no x, y and z");
  const int fnx = find_field(h, {"normal_x"}), fny = find_field(h, {"normal_y"}),
            fnz = find_field(h, {"normal_z"});
  // A packed colour is 4 bytes; an "rgb" of another size stays an attribute, never over-read.
  int frgb = find_field(h, {"rgb", "rgba"});
  if (frgb >= 0 && h.fields[frgb].size != 4) {
    detail::add_warning(report, path.string() + ": field " + h.fields[frgb].name + " has " +
                                    std::to_string(h.fields[frgb].size) +
                                    " bytes, not a packed 4-byte colour: kept as an attribute");
    frgb = -1;
  }
  const int fint = find_field(h, {"intensity"});
  const bool normals = fnx >= 0 && fny >= 0 && fnz >= 0;

  // All values as doubles, point by point (ascii), or a byte view of the binary body.
  std::vector<double> ascii_values;
  std::string decompressed;
  Layout layout{nullptr, false, n, h.point_step};
  const std::string_view body = data.substr(std::min(h.body_offset, data.size()));
  if (h.data == "ascii") {
    ascii_values = read_ascii_body(path, body, h, n);
  } else if (h.data == "binary") {
    if (body.size() < n * h.point_step)
      throw_format_error(path, 0,
                         "binary body holds " + std::to_string(body.size()) + " bytes, " +
                             std::to_string(n) + " points need " +
                             std::to_string(n * h.point_step) +
                             " (truncated file, or a POINTS count larger than the body)");
    layout.base = body.data();
  } else {
    decompressed = decompress_body(path, body, h, n);
    layout.base = decompressed.data();
    layout.soa = true;
  }
  const bool swap = std::endian::native == std::endian::big;  // PCD binary is little endian
  std::vector<std::size_t> first_value(h.fields.size());  // ascii: index of a field's first value
  for (std::size_t k = 1; k < h.fields.size(); ++k)
    first_value[k] = first_value[k - 1] + h.fields[k - 1].count;
  auto value = [&](int field, std::size_t i) -> double {
    const Field& f = h.fields[field];
    if (layout.base == nullptr) return ascii_values[i * h.values_per_point + first_value[field]];
    return detail::decode(f.scalar, layout.at(f, i, 0), swap);
  };
  // Packed colour: the 4 bytes b, g, r, a, stored as U4 or (PCL's habit) as the bits of an F4.
  auto packed = [&](int field, std::size_t i) -> std::uint32_t {
    const Field& f = h.fields[field];
    if (layout.base != nullptr) return detail::load<std::uint32_t>(layout.at(f, i, 0), swap);
    const double v = ascii_values[i * h.values_per_point + first_value[field]];
    const bool fits = f.type == 'F' ? std::abs(v) <= std::numeric_limits<float>::max()
                                    : v >= 0 && v <= std::numeric_limits<std::uint32_t>::max() &&
                                          v == std::floor(v);
    if (!fits)  // (a cast of a value the type cannot hold is undefined)
      throw_format_error(path, 0,
                         "point " + std::to_string(i) + ": packed colour " + std::to_string(v) +
                             " is not a 4-byte " + (f.type == 'F' ? "float" : "unsigned integer"));
    if (f.type == 'F') return std::bit_cast<std::uint32_t>(static_cast<float>(v));
    return static_cast<std::uint32_t>(v);
  };

  PointCloud cloud;
  cloud.positions.resize(n);
  if (normals) cloud.normals.resize(n);
  if (frgb >= 0) cloud.colors.resize(n);
  if (fint >= 0) cloud.intensities.resize(n);
  std::vector<std::pair<int, std::vector<double>*>> extras;
  for (std::size_t k = 0; k < h.fields.size(); ++k) {
    const int f = static_cast<int>(k);
    if (f == fx || f == fy || f == fz || f == frgb || f == fint || h.fields[k].name == "_" ||
        (normals && (f == fnx || f == fny || f == fnz)))
      continue;
    auto& v = cloud.attributes[h.fields[k].name];
    v.resize(n);
    extras.emplace_back(f, &v);
  }
  std::vector<char> keep(n, 1);
  std::size_t missing = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(value(fx, i), value(fy, i), value(fz, i));
    cloud.positions[i] = p;
    if (!p.allFinite()) {
      keep[i] = 0;
      ++missing;
      continue;
    }
    if (normals) cloud.normals[i] = Eigen::Vector3d(value(fnx, i), value(fny, i), value(fnz, i));
    if (frgb >= 0) {
      const std::uint32_t c = packed(frgb, i);
      cloud.colors[i] = Rgb{static_cast<std::uint8_t>(c >> 16), static_cast<std::uint8_t>(c >> 8),
                            static_cast<std::uint8_t>(c)};
    }
    if (fint >= 0) cloud.intensities[i] = static_cast<float>(value(fint, i));
    for (auto& [f, v] : extras) (*v)[i] = value(f, i);
  }
  if (h.height > 1) {
    GridShape grid{static_cast<int>(h.width), static_cast<int>(h.height), {}};
    grid.pixel.resize(n);
    for (std::size_t i = 0; i < n; ++i) grid.pixel[i] = static_cast<std::int32_t>(i);
    cloud.grid = std::move(grid);
  }
  if (options.grid) {
    if (cloud.grid)
      throw Error(ErrorCode::kUsage, path.string() + ": --grid given, but the file is organised");
    detail::apply_grid(cloud, *options.grid, path, report);  // NaN rows become missing returns
  } else {
    report.missing_returns += missing;
    if (missing > 0) detail::keep_points(cloud, keep);
  }
  const auto& vp = h.viewpoint;
  cloud.sensor_origin = Eigen::Vector3d(vp[0], vp[1], vp[2]);
  return cloud;
}

}  // namespace c2c::io
