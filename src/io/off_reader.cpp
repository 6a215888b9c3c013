// OFF meshes (Princeton shape benchmark, Geomview): OFF / COFF / NOFF headers.
#include <string>
#include <vector>

#include "c2c/core/error.h"
#include "c2c/io/formats.h"
#include "cloud_edit.h"
#include "file_buffer.h"

namespace c2c::io {

PointCloud parse_off(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report) {
  report.format = "off";
  detail::LineCursor lines(data);
  auto content_line = [&]() -> std::optional<std::string_view> {
    while (auto line = lines.next()) {
      std::string_view probe = *line;
      const std::string_view t = detail::next_token(probe);
      if (!t.empty() && t.front() != '#') return line;
    }
    return std::nullopt;
  };
  auto fail = [&](const std::string& what) { throw_format_error(path, lines.line(), what); };
  auto header = content_line();
  if (!header) fail("file has no OFF header");
  std::string_view rest = *header;
  const std::string_view magic = detail::next_token(rest);
  if (!magic.ends_with("OFF")) fail("not an OFF file (no 'OFF' header)");
  const bool vertex_colors = magic.find('C') != std::string_view::npos;
  const bool vertex_normals = magic.find('N') != std::string_view::npos;
  if (std::string_view probe = rest; detail::next_token(probe).empty()) {
    auto counts = content_line();
    if (!counts) fail("file ends before the vertex and face counts");
    rest = *counts;
  }
  const auto nv = detail::parse_int(detail::next_token(rest));
  const auto nf = detail::parse_int(detail::next_token(rest));
  if (!nv || !nf || *nv < 0 || *nf < 0) fail("expected vertex and face counts");
  if (*nv > std::numeric_limits<PointId>::max()) fail("more vertices than cloud2cad supports");

  PointCloud cloud;
  cloud.positions.reserve(detail::safe_reserve(*nv, data.size(), 6));
  if (vertex_normals) cloud.normals.reserve(detail::safe_reserve(*nv, data.size(), 6));
  if (vertex_colors) cloud.colors.reserve(detail::safe_reserve(*nv, data.size(), 6));
  for (std::int64_t i = 0; i < *nv; ++i) {
    auto line = content_line();
    if (!line)
      throw_format_error(path, 0,
                         "file ends after " + std::to_string(i) + " of " + std::to_string(*nv) +
                             " vertices (truncated file, or a "
                             "header count larger than the body)");
    std::string_view r = *line;
    double v[10];
    int got = 0;
    for (auto t = detail::next_token(r); !t.empty() && got < 10; t = detail::next_token(r)) {
      auto d = detail::parse_double(t);
      if (!d) fail("non-numeric value '" + std::string(t) + "'");
      v[got++] = *d;
    }
    const int need = 3 + (vertex_normals ? 3 : 0) + (vertex_colors ? 3 : 0);
    if (got < need)
      fail("vertex needs " + std::to_string(need) + " values, found " + std::to_string(got));
    const Eigen::Vector3d p(v[0], v[1], v[2]);
    if (!p.allFinite()) fail("non-finite coordinate");
    cloud.positions.push_back(p);
    int k = 3;
    if (vertex_normals) {
      cloud.normals.emplace_back(v[3], v[4], v[5]);
      k = 6;
    }
    if (vertex_colors) {
      const bool unit = v[k] <= 1 && v[k + 1] <= 1 && v[k + 2] <= 1 &&
                        (v[k] != std::floor(v[k]) || v[k + 1] != std::floor(v[k + 1]) ||
                         v[k + 2] != std::floor(v[k + 2]));
      cloud.colors.push_back(Rgb{detail::colour_byte(v[k], unit),
                                 detail::colour_byte(v[k + 1], unit),
                                 detail::colour_byte(v[k + 2], unit)});
    }
  }
  std::vector<PointId> poly;
  cloud.triangles.reserve(detail::safe_reserve(*nf, data.size(), 6));
  for (std::int64_t i = 0; i < *nf; ++i) {
    auto line = content_line();
    if (!line)
      throw_format_error(path, 0,
                         "file ends after " + std::to_string(i) + " of " + std::to_string(*nf) +
                             " faces (truncated file, or a "
                             "header count larger than the body)");
    std::string_view r = *line;
    const auto count = detail::parse_int(detail::next_token(r));
    if (!count) fail("face line does not start with a vertex count");
    if (*count < 3)
      fail("face with " + std::to_string(*count) + " vertices (a face needs 3 or more)");
    poly.clear();
    for (std::int64_t j = 0; j < *count; ++j) {
      const std::string_view t = detail::next_token(r);
      const auto id = detail::parse_int(t);
      if (!id)
        fail(t.empty() ? "face has fewer indices than its count"
                       : "non-integer vertex index '" + std::string(t) + "'");
      if (*id < 0 || *id >= *nv)
        fail("vertex index " + std::to_string(*id) + " out of range (the file has " +
             std::to_string(*nv) + " vertices)");
      poly.push_back(static_cast<PointId>(*id));
    }
    detail::add_polygon(cloud, poly, report);
  }
  if (options.grid) detail::apply_grid(cloud, *options.grid, path, report);
  return cloud;
}

}  // namespace c2c::io
