// Wavefront OBJ meshes: v (with optional r g b), vn, f in every slash form, negative indices.
#include <string>
#include <vector>

#include "c2c/core/error.h"
#include "c2c/io/formats.h"
#include "cloud_edit.h"
#include "file_buffer.h"

namespace c2c::io {

PointCloud parse_obj(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report) {
  report.format = "obj";
  PointCloud cloud;
  std::vector<Eigen::Vector3d> vn;
  std::vector<Rgb> colors;
  struct Corner {
    PointId v;
    std::int64_t n;  // -1 when the corner names no normal
  };
  std::vector<Corner> corners;  // normals named by faces, applied once all vn are known
  std::vector<std::pair<std::int64_t, std::vector<std::int64_t>>> faces;  // (line, raw v ids)
  detail::LineCursor lines(data);
  auto fail = [&](const std::string& what) { throw_format_error(path, lines.line(), what); };
  auto numbers = [&](std::string_view& rest, double* out, int max) {
    int got = 0;
    for (auto t = detail::next_token(rest); !t.empty() && got < max; t = detail::next_token(rest)) {
      auto d = detail::parse_double(t);
      if (!d) fail("non-numeric value '" + std::string(t) + "'");
      out[got++] = *d;
    }
    return got;
  };
  bool any_color = false;
  while (auto line = lines.next()) {
    std::string_view rest = *line;
    const std::string_view key = detail::next_token(rest);
    if (key == "v") {
      double v[6];
      const int got = numbers(rest, v, 6);
      if (got < 3) fail("vertex needs 3 coordinates, found " + std::to_string(got));
      const Eigen::Vector3d p(v[0], v[1], v[2]);
      if (!p.allFinite()) fail("non-finite coordinate");
      cloud.positions.push_back(p);
      if (got == 6) {
        any_color = true;
        colors.push_back(Rgb{detail::colour_byte(v[3], true), detail::colour_byte(v[4], true),
                             detail::colour_byte(v[5], true)});
      } else {
        colors.push_back(Rgb{});
      }
    } else if (key == "vn") {
      double v[3];
      if (numbers(rest, v, 3) != 3) fail("normal needs 3 components");
      vn.emplace_back(v[0], v[1], v[2]);
    } else if (key == "f") {
      std::vector<std::int64_t> ids;
      for (auto t = detail::next_token(rest); !t.empty(); t = detail::next_token(rest)) {
        const std::size_t s1 = t.find('/');
        const auto v = detail::parse_int(t.substr(0, s1));
        if (!v || *v == 0) fail("bad face corner '" + std::string(t) + "'");
        std::int64_t vid = *v > 0 ? *v - 1 : std::int64_t(cloud.positions.size()) + *v;
        std::int64_t nid = -1;
        if (s1 != std::string_view::npos) {
          const std::size_t s2 = t.find('/', s1 + 1);
          if (s2 != std::string_view::npos && s2 + 1 < t.size()) {
            const auto n = detail::parse_int(t.substr(s2 + 1));
            if (!n || *n == 0) fail("bad normal index in '" + std::string(t) + "'");
            nid = *n > 0 ? *n - 1 : std::int64_t(vn.size()) + *n;
          }
        }
        if (vid < 0 || vid >= std::int64_t(cloud.positions.size()))
          fail("vertex index " + std::string(t.substr(0, s1)) + " out of range (" +
               std::to_string(cloud.positions.size()) + " vertices so far)");
        ids.push_back(vid);
        corners.push_back({static_cast<PointId>(vid), nid});
      }
      if (ids.size() < 3)
        fail("face with " + std::to_string(ids.size()) + " vertices (a face needs 3 or more)");
      faces.emplace_back(lines.line(), std::move(ids));
    }
    // vt, g, o, s, usemtl, mtllib, l, comments: not needed for geometry.
  }
  std::vector<PointId> poly;
  for (const auto& [line, ids] : faces) {
    poly.assign(ids.begin(), ids.end());
    detail::add_polygon(cloud, poly, report);
  }
  if (any_color) cloud.colors = std::move(colors);
  // Per-vertex normals: through the faces' v//vn references, or by order when counts agree.
  if (!vn.empty()) {
    std::vector<Eigen::Vector3d> normals(cloud.size(), Eigen::Vector3d::Zero());
    std::vector<char> has(cloud.size(), 0);
    for (const Corner& c : corners)
      if (c.n >= 0 && c.n < std::int64_t(vn.size())) {
        normals[c.v] = vn[c.n];
        has[c.v] = 1;
      }
    bool all = std::all_of(has.begin(), has.end(), [](char h) { return h != 0; });
    if (!all && vn.size() == cloud.size()) {
      normals = vn;
      all = true;
    }
    if (all) cloud.normals = std::move(normals);
  }
  if (options.grid) detail::apply_grid(cloud, *options.grid, path, report);
  return cloud;
}

}  // namespace c2c::io
