#include "c2c/io/read_scan.h"

#include "c2c/core/error.h"
#include "c2c/io/formats.h"
#include "file_buffer.h"

namespace c2c::io {

std::string format_name(ScanFormat f) {
  switch (f) {
    case ScanFormat::kPly:
      return "ply";
    case ScanFormat::kPcd:
      return "pcd";
    case ScanFormat::kLas:
      return "las";
    case ScanFormat::kXyz:
      return "xyz";
    case ScanFormat::kOff:
      return "off";
    case ScanFormat::kObj:
      return "obj";
    case ScanFormat::kStl:
      return "stl";
  }
  return "?";
}

namespace {

bool mostly_text(std::string_view head) {
  std::size_t binary = 0;
  for (char c : head) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 9 || (u > 13 && u < 32) || u == 127) ++binary;
  }
  return binary == 0;
}

// OBJ by content: the first content lines use only OBJ keywords, and one of them is a vertex.
bool has_obj_lines(std::string_view head) {
  detail::LineCursor lines(head);
  bool vertex = false;
  for (int seen = 0; seen < 50;) {
    auto line = lines.next();
    if (!line) break;
    std::string_view rest = *line;
    const std::string_view key = detail::next_token(rest);
    if (key.empty() || key.front() == '#') continue;
    ++seen;
    if (key == "v")
      vertex = true;
    else if (key != "vn" && key != "vt" && key != "f" && key != "o" && key != "g" &&
             key != "mtllib" && key != "usemtl" && key != "s" && key != "l")
      return false;
  }
  return vertex;
}

bool starts_numeric(std::string_view head) {
  detail::LineCursor lines(head);
  while (auto line = lines.next()) {
    std::string_view rest = *line;
    const std::string_view tok = detail::next_token(rest, detail::kCsvSeparators);
    if (tok.empty() || tok.front() == '#' || tok.starts_with("//") || tok.front() == '%') continue;
    if (detail::parse_double(tok)) return true;
    // A header line naming the columns: the next content line decides.
    return std::isalpha(static_cast<unsigned char>(tok.front())) &&
           starts_numeric(head.substr(lines.offset()));
  }
  return false;
}

}  // namespace

ScanFormat detect_format(const std::filesystem::path& path, std::string_view head) {
  if (head.starts_with("\xEF\xBB\xBF")) head.remove_prefix(3);  // a UTF-8 byte order mark
  // Unambiguous magic first.
  if (head.starts_with("ply\n") || head.starts_with("ply\r\n")) return ScanFormat::kPly;
  if (head.starts_with("# .PCD") || head.starts_with("VERSION") || head.starts_with("FIELDS"))
    return ScanFormat::kPcd;
  if (head.starts_with("LASF")) return ScanFormat::kLas;
  for (std::string_view m : {"OFF", "COFF", "NOFF", "CNOFF", "NCOFF"})
    if (head.starts_with(m) && head.size() > m.size() &&
        std::isspace(static_cast<unsigned char>(head[m.size()])))
      return ScanFormat::kOff;
  if (head.starts_with("solid") && head.find("facet") != std::string_view::npos)
    return ScanFormat::kStl;
  const std::string ext = detail::lower(path.extension().string());
  if (ext == ".stl") return ScanFormat::kStl;
  if (ext == ".las" || ext == ".laz") return ScanFormat::kLas;
  if (!mostly_text(head.substr(0, 4096))) {
    throw Error(
        ErrorCode::kFormat,
        path.string() + ": unknown format (binary content that is not PLY, PCD, LAS or STL)");
  }
  if (ext == ".obj") return ScanFormat::kObj;
  if (ext == ".ply") return ScanFormat::kPly;
  if (ext == ".pcd") return ScanFormat::kPcd;
  if (ext == ".off") return ScanFormat::kOff;
  if (ext == ".xyz" || ext == ".pts" || ext == ".csv" || ext == ".txt" || ext == ".asc" ||
      ext == ".xyzn" || ext == ".xyzrgb")
    return ScanFormat::kXyz;
  if (has_obj_lines(head)) return ScanFormat::kObj;
  if (starts_numeric(head)) return ScanFormat::kXyz;
  throw Error(
      ErrorCode::kFormat,
      path.string() + ": unknown format (expected PLY, PCD, LAS, XYZ/PTS/CSV, OFF, OBJ or STL)");
}

PointCloud read_scan(const std::filesystem::path& path, const ReadOptions& options,
                     ReadReport* report) {
  const std::string data = detail::read_file(path);
  ReadReport local;
  ReadReport& rep = report ? *report : local;
  const ScanFormat format = detect_format(path, std::string_view(data).substr(0, 65536));
  PointCloud cloud;
  switch (format) {
    case ScanFormat::kPly:
      cloud = parse_ply(path, data, options, rep);
      break;
    case ScanFormat::kPcd:
      cloud = parse_pcd(path, data, options, rep);
      break;
    case ScanFormat::kLas:
      cloud = parse_las(path, data, options, rep);
      break;
    case ScanFormat::kXyz:
      cloud = parse_xyz(path, data, options, rep);
      break;
    case ScanFormat::kOff:
      cloud = parse_off(path, data, options, rep);
      break;
    case ScanFormat::kObj:
      cloud = parse_obj(path, data, options, rep);
      break;
    case ScanFormat::kStl:
      cloud = parse_stl(path, data, options, rep);
      break;
  }
  if (cloud.empty())
    throw Error(ErrorCode::kInput, path.string() + ": the file holds no points" +
                                       (rep.missing_returns ? " (every return is missing)" : ""));
  cloud.check_consistent();
  return cloud;
}

}  // namespace c2c::io
