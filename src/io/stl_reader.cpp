// STL meshes, ascii and binary; coincident corners are welded into shared vertices.
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "c2c/core/error.h"
#include "c2c/io/formats.h"
#include "cloud_edit.h"
#include "file_buffer.h"
#include "scalar_type.h"

namespace c2c::io {

namespace {

struct KeyHash {
  std::size_t operator()(const std::array<std::uint64_t, 3>& k) const {
    std::size_t h = 1469598103934665603ull;
    for (std::uint64_t v : k) h = (h ^ v) * 1099511628211ull;
    return h;
  }
};

class Welder {
 public:
  explicit Welder(PointCloud& cloud) : cloud_(cloud) {}
  PointId add(const Eigen::Vector3d& p) {
    std::array<std::uint64_t, 3> key;
    for (int i = 0; i < 3; ++i) {
      const double c = p[i] == 0.0 ? 0.0 : p[i];  // -0 and +0 are one point
      std::memcpy(&key[i], &c, sizeof(double));
    }
    auto [it, inserted] = ids_.try_emplace(key, static_cast<PointId>(cloud_.positions.size()));
    if (inserted) cloud_.positions.push_back(p);
    return it->second;
  }

 private:
  PointCloud& cloud_;
  std::unordered_map<std::array<std::uint64_t, 3>, PointId, KeyHash> ids_;
};

bool is_binary_stl(std::string_view data) {
  if (data.size() < 84) return false;
  const auto n = detail::load_le<std::uint32_t>(data.data() + 80);
  return data.size() == 84 + std::uint64_t(n) * 50;
}

}  // namespace

PointCloud parse_stl(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report) {
  report.format = "stl";
  PointCloud cloud;
  Welder welder(cloud);
  std::vector<PointId> tri(3);
  if (is_binary_stl(data)) {
    const auto n = detail::load_le<std::uint32_t>(data.data() + 80);
    cloud.triangles.reserve(n);
    for (std::uint32_t f = 0; f < n; ++f) {
      const char* rec = data.data() + 84 + std::size_t(f) * 50;
      for (int c = 0; c < 3; ++c) {
        Eigen::Vector3d p;
        for (int k = 0; k < 3; ++k) p[k] = detail::load_le<float>(rec + 12 + 12 * c + 4 * k);
        if (!p.allFinite())
          throw_format_error(path, 0, "facet " + std::to_string(f) + ": non-finite coordinate");
        tri[c] = welder.add(p);
      }
      detail::add_polygon(cloud, tri, report);
    }
  } else {
    // Binary STL headers often start with "solid" too; an ascii STL has "facet" lines.
    const bool ascii =
        data.starts_with("solid") && (data.find("facet") != std::string_view::npos ||
                                      data.find("endsolid") != std::string_view::npos);
    if (!ascii && data.size() >= 84) {
      const auto n = detail::load_le<std::uint32_t>(data.data() + 80);
      throw_format_error(path, 0,
                         "binary STL of " + std::to_string(data.size()) + " bytes, but its " +
                             std::to_string(n) + " facets need " +
                             std::to_string(84 + std::uint64_t(n) * 50) +
                             " (truncated file, or a count larger than the body)");
    }
    if (!ascii)
      throw_format_error(path, 0,
                         "not an STL file (too short for binary, no 'solid' line with facets)");
    detail::LineCursor lines(data);
    int corner = 0;
    std::uint64_t facets = 0;
    while (auto line = lines.next()) {
      std::string_view rest = *line;
      const std::string_view key = detail::next_token(rest);
      auto fail = [&](const std::string& what) { throw_format_error(path, lines.line(), what); };
      if (key == "vertex") {
        if (corner >= 3) fail("facet with more than 3 vertices");
        Eigen::Vector3d p;
        for (int k = 0; k < 3; ++k) {
          const std::string_view t = detail::next_token(rest);
          auto d = detail::parse_double(t);
          if (!d) fail("non-numeric coordinate '" + std::string(t) + "'");
          p[k] = *d;
        }
        if (!p.allFinite()) fail("non-finite coordinate");
        tri[corner++] = welder.add(p);
      } else if (key == "endfacet") {
        if (corner != 3)
          fail("facet with " + std::to_string(corner) + " vertices (a face needs 3)");
        detail::add_polygon(cloud, tri, report);
        corner = 0;
        ++facets;
      }
    }
    if (corner != 0) throw_format_error(path, 0, "file ends inside a facet (truncated file?)");
    if (facets == 0) throw_format_error(path, 0, "no facets in the file");
  }
  if (options.grid) detail::apply_grid(cloud, *options.grid, path, report);
  return cloud;
}

}  // namespace c2c::io
