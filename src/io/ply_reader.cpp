// PLY 1.0 reader (Turk's format as written by Stanford tools, MeshLab, CloudCompare, Open3D).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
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

struct Property {
  std::string name;
  Scalar type = Scalar::kF32;
  bool is_list = false;
  Scalar count_type = Scalar::kU8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
};

enum class Encoding { kAscii, kLittle, kBig };

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;
  std::int64_t body_line = 0;  // line number of the first body line (ascii)
  std::optional<int> num_cols, num_rows;
  std::optional<Eigen::Vector3d> sensor_origin;  // obj_info sensor_origin X Y Z
};

Header parse_header(const std::filesystem::path& path, std::string_view data) {
  detail::LineCursor lines(data);
  Header h;
  auto first = lines.next();
  if (!first || *first != "ply") throw_format_error(path, 1, "not a PLY file (no 'ply' magic)");
  bool have_format = false;
  while (auto line = lines.next()) {
    std::string_view rest = *line;
    const std::string_view key = detail::next_token(rest);
    auto fail = [&](const std::string& what) { throw_format_error(path, lines.line(), what); };
    if (key == "end_header") {
      h.body_offset = lines.offset();
      h.body_line = lines.line() + 1;
      if (!have_format) fail("header has no 'format' line");
      return h;
    }
    if (key.empty() || key == "comment") continue;
    if (key == "format") {
      if (have_format) fail("a second 'format' line");
      const std::string_view enc = detail::next_token(rest);
      if (enc == "ascii")
        h.encoding = Encoding::kAscii;
      else if (enc == "binary_little_endian")
        h.encoding = Encoding::kLittle;
      else if (enc == "binary_big_endian")
        h.encoding = Encoding::kBig;
      else
        fail("unknown PLY format '" + std::string(enc) + "'");
      have_format = true;
    } else if (key == "obj_info") {
      const std::string_view what = detail::next_token(rest);
      if (what == "sensor_origin") {
        const auto x = detail::parse_double(detail::next_token(rest)),
                   y = detail::parse_double(detail::next_token(rest)),
                   z = detail::parse_double(detail::next_token(rest));
        if (!x || !y || !z) fail("obj_info sensor_origin needs three numbers");
        h.sensor_origin = Eigen::Vector3d(*x, *y, *z);
        continue;
      }
      const auto value = detail::parse_int(detail::next_token(rest));
      if (value && *value > 0 && *value < (1 << 24)) {
        if (what == "num_cols") h.num_cols = static_cast<int>(*value);
        if (what == "num_rows") h.num_rows = static_cast<int>(*value);
      }
    } else if (key == "element") {
      Element e;
      e.name = std::string(detail::next_token(rest));
      const auto count = detail::parse_int(detail::next_token(rest));
      if (e.name.empty() || !count || *count < 0) fail("malformed element line");
      e.count = static_cast<std::uint64_t>(*count);
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) fail("property before any element");
      Property p;
      std::string_view type = detail::next_token(rest);
      if (type == "list") {
        p.is_list = true;
        const std::string_view ctype = detail::next_token(rest);
        auto c = detail::ply_scalar(ctype);
        if (!c || detail::scalar_is_float(*c))
          fail("unsupported list count type '" + std::string(ctype) + "'");
        p.count_type = *c;
        type = detail::next_token(rest);
      }
      auto t = detail::ply_scalar(type);
      if (!t) fail("unsupported property type '" + std::string(type) + "'");
      p.type = *t;
      p.name = std::string(detail::next_token(rest));
      if (p.name.empty()) fail("property without a name");
      h.elements.back().props.push_back(std::move(p));
    } else {
      fail("unknown header keyword '" + std::string(key) + "'");
    }
  }
  throw_format_error(path, 0, "header has no 'end_header' line");
}

// Reads values of the body in order, ascii or binary, with errors naming the element.
class Body {
 public:
  Body(const std::filesystem::path& path, std::string_view data, const Header& h)
      : path_(path),
        data_(data),
        pos_(h.body_offset),
        ascii_(h.encoding == Encoding::kAscii),
        swap_((h.encoding == Encoding::kBig) != (std::endian::native == std::endian::big)),
        line_(h.body_line - 1) {}

  void start(const Element& e, std::uint64_t index) {
    element_ = &e;
    index_ = index;
    if (ascii_) next_line();
  }

  double value(Scalar t) {
    if (ascii_) {
      std::string_view tok = detail::next_token(rest_);
      if (tok.empty()) fail("fewer values than the header declares");
      auto v = detail::parse_double(tok);
      if (!v) fail("non-numeric value '" + std::string(tok) + "'");
      // An integer property (a list length, a vertex index) holds an integer, never nan or 1.5.
      if (!detail::scalar_is_float(t) && !(std::isfinite(*v) && *v == std::floor(*v)))
        fail("value '" + std::string(tok) + "' of an integer property is not an integer");
      return *v;
    }
    const std::size_t n = detail::scalar_size(t);
    if (pos_ + n > data_.size()) truncated();
    const double v = detail::decode(t, data_.data() + pos_, swap_);
    pos_ += n;
    return v;
  }

  std::uint64_t list_count(const Property& p) {
    const double c = value(p.count_type);
    if (c < 0) fail("negative list length");
    // Every entry takes a byte at least: a longer list cannot be in what is left (ascii: of this
    // line and the rest).
    if (c > double(remaining() + (ascii_ ? rest_.size() : 0)))
      fail("list length " + std::to_string(std::uint64_t(std::min(c, 1e19))) +
           " longer than the file");
    const auto n = static_cast<std::uint64_t>(c);
    // Even one byte per entry must fit in what is left.
    if (!ascii_ && n * detail::scalar_size(p.type) > data_.size() - pos_) truncated();
    return n;
  }

  // A vertex index (of a face or a range-grid cell): an integer below the vertex count.
  PointId vertex_index(Scalar t, std::uint64_t vertex_count) {
    const double v = value(t);
    if (!(v >= 0 && v < static_cast<double>(vertex_count)) || v != std::floor(v)) {
      char shown[32];
      std::snprintf(shown, sizeof shown, "%.17g", v);
      fail("vertex index " + std::string(shown) + " out of range (the file has " +
           std::to_string(vertex_count) + " vertices)");
    }
    return static_cast<PointId>(v);
  }

  void skip(const Property& p) {
    if (!p.is_list) {
      value(p.type);
      return;
    }
    const std::uint64_t n = list_count(p);
    if (ascii_) {
      for (std::uint64_t i = 0; i < n; ++i) value(p.type);
    } else {
      pos_ += n * detail::scalar_size(p.type);
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    // Before the first element is read (a header that lacks what the body needs) there is no
    // element to name: the message names it itself.
    const std::string where =
        element_ ? "element " + element_->name + " " + std::to_string(index_) + ": " : "";
    throw_format_error(path_, ascii_ && element_ ? line_ : 0, where + what);
  }

  std::size_t remaining() const { return data_.size() - std::min(pos_, data_.size()); }

 private:
  void next_line() {
    while (pos_ < data_.size()) {
      std::size_t end = data_.find('\n', pos_);
      if (end == std::string_view::npos) end = data_.size();
      rest_ = data_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      std::string_view probe = rest_;
      if (!detail::next_token(probe).empty()) return;
    }
    truncated();
  }
  [[noreturn]] void truncated() const {
    throw_format_error(path_, 0,
                       "body ends in element " + element_->name + " " + std::to_string(index_) +
                           " of " + std::to_string(element_->count) +
                           " (truncated file, or a header count larger than the body)");
  }

  const std::filesystem::path& path_;
  std::string_view data_;
  std::size_t pos_;
  bool ascii_;
  bool swap_;
  std::int64_t line_;
  std::string_view rest_;
  const Element* element_ = nullptr;
  std::uint64_t index_ = 0;
};

enum Slot : int { kX, kY, kZ, kNx, kNy, kNz, kR, kG, kB, kIntensity, kAttr, kSkip };

Slot slot_of(const Property& p) {
  if (p.is_list) return kSkip;
  const std::string n = detail::lower(p.name);
  if (n == "x") return kX;
  if (n == "y") return kY;
  if (n == "z") return kZ;
  if (n == "nx" || n == "normal_x") return kNx;
  if (n == "ny" || n == "normal_y") return kNy;
  if (n == "nz" || n == "normal_z") return kNz;
  if (n == "red" || n == "r" || n == "diffuse_red") return kR;
  if (n == "green" || n == "g" || n == "diffuse_green") return kG;
  if (n == "blue" || n == "b" || n == "diffuse_blue") return kB;
  if (n == "intensity" || n == "scalar_intensity") return kIntensity;
  return kAttr;
}

void read_vertices(Body& body, const Element& e, PointCloud& cloud, bool allow_missing) {
  std::vector<Slot> slots;
  std::array<bool, kSkip> present{};
  std::vector<std::string> attr_names;
  for (const Property& p : e.props) {
    Slot s = slot_of(p);
    if (s != kSkip && s != kAttr && present[s]) s = kAttr;  // a repeated name keeps its data
    slots.push_back(s);
    if (s == kAttr) {  // a name given twice keeps both values: the second as NAME_2, and so on
      std::string name = p.name;
      for (int k = 2; std::find(attr_names.begin(), attr_names.end(), name) != attr_names.end();
           ++k)
        name = p.name + "_" + std::to_string(k);
      attr_names.push_back(name);
    }
    if (s != kSkip) present[s] = true;
  }
  if (!present[kX] || !present[kY] || !present[kZ])
    body.fail("vertex element has no x, y and z properties");
  const bool normals = present[kNx] && present[kNy] && present[kNz];
  const bool colors = present[kR] && present[kG] && present[kB];
  const std::size_t n = detail::safe_reserve(e.count, body.remaining(), e.props.size());
  cloud.positions.reserve(n);
  if (normals) cloud.normals.reserve(n);
  if (colors) cloud.colors.reserve(n);
  if (present[kIntensity]) cloud.intensities.reserve(n);
  std::vector<std::vector<double>*> attrs;
  for (const std::string& name : attr_names) {
    auto& v = cloud.attributes[name];
    v.reserve(n);
    attrs.push_back(&v);
  }
  std::array<bool, 3> float_rgb{};  // float colours are in [0, 1]
  for (std::size_t k = 0; k < slots.size(); ++k)
    if (slots[k] >= kR && slots[k] <= kB)
      float_rgb[slots[k] - kR] = detail::scalar_is_float(e.props[k].type);
  std::array<double, kSkip> vals{};
  for (std::uint64_t i = 0; i < e.count; ++i) {
    body.start(e, i);
    std::size_t a = 0;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      const Slot s = slots[k];
      if (s == kSkip) {
        body.skip(e.props[k]);
      } else {
        const double v = body.value(e.props[k].type);
        if (s == kAttr)
          attrs[a++]->push_back(v);
        else
          vals[s] = v;
      }
    }
    const Eigen::Vector3d p(vals[kX], vals[kY], vals[kZ]);
    if (!allow_missing && !p.allFinite()) body.fail("non-finite coordinate");
    cloud.positions.push_back(p);
    if (normals) cloud.normals.emplace_back(vals[kNx], vals[kNy], vals[kNz]);
    if (present[kIntensity]) cloud.intensities.push_back(static_cast<float>(vals[kIntensity]));
    if (colors)
      cloud.colors.push_back(Rgb{detail::colour_byte(vals[kR], float_rgb[0]),
                                 detail::colour_byte(vals[kG], float_rgb[1]),
                                 detail::colour_byte(vals[kB], float_rgb[2])});
  }
}

void read_faces(Body& body, const Element& e, PointCloud& cloud, std::uint64_t vertex_count,
                ReadReport& report) {
  int list = -1;
  for (std::size_t k = 0; k < e.props.size(); ++k)
    if (e.props[k].is_list &&
        (e.props[k].name == "vertex_indices" || e.props[k].name == "vertex_index"))
      list = static_cast<int>(k);
  if (list < 0) body.fail("face element has no vertex_indices list");
  cloud.triangles.reserve(detail::safe_reserve(e.count, body.remaining(), 4));
  std::vector<PointId> poly;
  for (std::uint64_t i = 0; i < e.count; ++i) {
    body.start(e, i);
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      if (static_cast<int>(k) != list) {
        body.skip(e.props[k]);
        continue;
      }
      const std::uint64_t n = body.list_count(e.props[k]);
      if (n < 3) body.fail("face with " + std::to_string(n) + " vertices (a face needs 3 or more)");
      poly.clear();
      for (std::uint64_t j = 0; j < n; ++j) {
        poly.push_back(body.vertex_index(e.props[k].type, vertex_count));
      }
      detail::add_polygon(cloud, poly, report);
    }
  }
}

// Stanford range images: one list per grid cell holding the vertex seen there (or nothing).
void read_range_grid(Body& body, const Element& e, const Header& h, PointCloud& cloud,
                     std::uint64_t vertex_count, const std::filesystem::path& path,
                     ReadReport& report) {
  if (!h.num_cols || !h.num_rows ||
      std::uint64_t(*h.num_cols) * std::uint64_t(*h.num_rows) != e.count)
    body.fail("range_grid count does not match obj_info num_cols x num_rows");
  if (cloud.size() != vertex_count) body.fail("range_grid element before the vertex element");
  if (std::none_of(e.props.begin(), e.props.end(), [](const Property& p) { return p.is_list; }))
    body.fail("range_grid element has no vertex_indices list");
  std::vector<std::int32_t> pixel(vertex_count, -1);
  for (std::uint64_t i = 0; i < e.count; ++i) {
    body.start(e, i);
    for (const Property& p : e.props) {
      if (!p.is_list) {
        body.skip(p);
        continue;
      }
      const std::uint64_t n = body.list_count(p);
      if (n == 0) ++report.missing_returns;
      for (std::uint64_t j = 0; j < n; ++j) {
        pixel[static_cast<std::size_t>(body.vertex_index(p.type, vertex_count))] =
            static_cast<std::int32_t>(i);
      }
    }
  }
  for (std::int32_t px : pixel)
    if (px < 0) {
      detail::add_warning(report, path.string() +
                                      ": range_grid leaves vertices without a cell; "
                                      "grid structure ignored");
      return;
    }
  cloud.grid = GridShape{*h.num_cols, *h.num_rows, std::move(pixel)};
}

}  // namespace

PointCloud parse_ply(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report) {
  report.format = "ply";
  const Header h = parse_header(path, data);
  const Element* vertex = nullptr;
  bool has_range_grid = false;
  for (const Element& e : h.elements) {
    if (e.name == "vertex") vertex = &e;
    if (e.name == "range_grid") has_range_grid = true;
  }
  if (!vertex) throw_format_error(path, 0, "no 'element vertex' in the header");
  if (vertex->count > std::uint64_t(std::numeric_limits<PointId>::max()))
    throw_format_error(path, 0, "more vertices than cloud2cad supports (2^31 - 1)");
  const bool header_grid = h.num_cols && h.num_rows &&
                           std::uint64_t(*h.num_cols) * std::uint64_t(*h.num_rows) == vertex->count;
  const bool allow_missing = has_range_grid || header_grid || options.grid.has_value();

  PointCloud cloud;
  Body body(path, data, h);
  for (const Element& e : h.elements) {
    if (&e == vertex) {
      read_vertices(body, e, cloud, allow_missing);
    } else if (e.name == "face") {
      read_faces(body, e, cloud, vertex->count, report);
    } else if (e.name == "range_grid") {
      read_range_grid(body, e, h, cloud, vertex->count, path, report);
    } else if (!e.props.empty()) {  // an element of no properties takes no bytes (nor lines)
      for (std::uint64_t i = 0; i < e.count; ++i) {
        body.start(e, i);
        for (const Property& p : e.props) body.skip(p);
      }
    }
  }
  if (options.grid) {
    detail::apply_grid(cloud, *options.grid, path, report);
  } else if (!cloud.grid && header_grid && !has_range_grid) {
    detail::apply_grid(cloud, GridSize{*h.num_cols, *h.num_rows}, path, report);
  } else if (cloud.grid || has_range_grid) {
    std::vector<char> keep(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) keep[i] = cloud.positions[i].allFinite();
    detail::keep_points(cloud, keep);
  }
  cloud.sensor_origin = h.sensor_origin;
  return cloud;
}

}  // namespace c2c::io
