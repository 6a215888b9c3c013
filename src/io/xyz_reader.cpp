// Delimited text point clouds: XYZ, PTS, CSV, TXT, ASC.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "c2c/core/error.h"
#include "c2c/io/formats.h"
#include "cloud_edit.h"
#include "file_buffer.h"

namespace c2c::io {

namespace {

constexpr std::size_t kMaxColumns = 256;  // a point of a scan has a few dozen values at most

bool is_comment(std::string_view line) {
  std::string_view rest = line;
  const std::string_view t = detail::next_token(rest, detail::kCsvSeparators);
  return t.empty() || t.front() == '#' || t.starts_with("//") || t.front() == '%';
}

// A value with a decimal comma ("1,5", as a spreadsheet in a German or French locale writes with
// ';' between the columns) read as 1.5.
std::optional<double> parse_decimal_comma(std::string_view tok) {
  std::string s(tok);
  std::replace(s.begin(), s.end(), ',', '.');
  return detail::parse_double(s);
}

bool looks_like_name(std::string_view tok) {
  return !tok.empty() && (std::isalpha(static_cast<unsigned char>(tok.front())) || tok[0] == '_') &&
         !detail::parse_double(tok);
}

enum class Column { kX, kY, kZ, kNx, kNy, kNz, kR, kG, kB, kIntensity, kAttr };

std::vector<Column> columns_from_names(const std::vector<std::string>& names) {
  std::vector<Column> out;
  for (const std::string& raw : names) {
    const std::string n = detail::lower(raw);
    if (n == "x" || n == "//x")
      out.push_back(Column::kX);
    else if (n == "y")
      out.push_back(Column::kY);
    else if (n == "z")
      out.push_back(Column::kZ);
    else if (n == "nx" || n == "normal_x")
      out.push_back(Column::kNx);
    else if (n == "ny" || n == "normal_y")
      out.push_back(Column::kNy);
    else if (n == "nz" || n == "normal_z")
      out.push_back(Column::kNz);
    else if (n == "r" || n == "red")
      out.push_back(Column::kR);
    else if (n == "g" || n == "green")
      out.push_back(Column::kG);
    else if (n == "b" || n == "blue")
      out.push_back(Column::kB);
    else if (n == "i" || n == "intensity" || n == "scalar_intensity")
      out.push_back(Column::kIntensity);
    else
      out.push_back(Column::kAttr);
  }
  return out;
}

// Without a header: x y z first, then groups of three that are colours (integers 0..255) or unit
// normals, and single columns (the first an intensity). A .pts file follows the PTS convention
// x y z intensity r g b.
std::vector<Column> columns_by_content(const std::vector<double>& v, std::size_t ncols,
                                       bool pts_convention) {
  const std::size_t rows = v.size() / ncols;
  auto all_rows = [&](auto pred) {
    for (std::size_t r = 0; r < rows; ++r)
      if (!pred(&v[r * ncols])) return false;
    return true;
  };
  auto rgb_at = [&](std::size_t c) {
    return all_rows([c](const double* row) {
      for (std::size_t k = c; k < c + 3; ++k)
        if (row[k] < 0 || row[k] > 255 || row[k] != std::floor(row[k])) return false;
      return true;
    });
  };
  auto unit_at = [&](std::size_t c) {
    return all_rows([c](const double* row) {
      const double len =
          std::sqrt(row[c] * row[c] + row[c + 1] * row[c + 1] + row[c + 2] * row[c + 2]);
      return std::abs(len - 1.0) < 1e-2;
    });
  };
  std::vector<Column> out{Column::kX, Column::kY, Column::kZ};
  bool have_rgb = false, have_normal = false, have_intensity = false;
  std::size_t c = 3;
  if (pts_convention && ncols == 7 && rgb_at(4)) {
    return {Column::kX, Column::kY, Column::kZ, Column::kIntensity,
            Column::kR, Column::kG, Column::kB};
  }
  while (c < ncols) {
    if (c + 3 <= ncols && !have_rgb && rgb_at(c) && !(unit_at(c) && !have_normal)) {
      out.insert(out.end(), {Column::kR, Column::kG, Column::kB});
      have_rgb = true;
      c += 3;
    } else if (c + 3 <= ncols && !have_normal && unit_at(c)) {
      out.insert(out.end(), {Column::kNx, Column::kNy, Column::kNz});
      have_normal = true;
      c += 3;
    } else {
      out.push_back(have_intensity ? Column::kAttr : Column::kIntensity);
      have_intensity = true;
      ++c;
    }
  }
  return out;
}

// Columns split by ';' mean the commas are decimal commas (a spreadsheet's CSV in a locale that
// writes 1,5); otherwise ',' and ';' both split columns. The first three lines that are not
// comments decide (the first may name the columns): a line of at least three ';' columns, each a
// number once its comma is a point, one with a comma.
bool uses_decimal_commas(std::string_view data) {
  auto decimal_comma_line = [](std::string_view line) {
    std::size_t columns = 0;
    bool comma = false;
    for (auto t = detail::next_token(line, ";"); !t.empty(); t = detail::next_token(line, ";")) {
      if (!parse_decimal_comma(t)) return false;
      comma |= t.find(',') != std::string_view::npos;
      ++columns;
    }
    return comma && columns >= 3;
  };
  bool decimal_commas = false;
  int looked = 0;
  for (detail::LineCursor probe(data); auto line = probe.next();) {
    if (is_comment(*line)) continue;
    decimal_commas |= decimal_comma_line(*line);
    if (++looked == 3) break;
  }
  return decimal_commas;
}

// The file's numbers: ncols per point, row after row, with the header's column names and a PTS
// count line when there are.
struct Table {
  std::vector<std::string> names;
  std::optional<std::uint64_t> count_line;
  std::size_t ncols = 0;
  std::vector<double> values;
};

Table read_table(const std::filesystem::path& path, std::string_view data,
                 const ReadOptions& options, ReadReport& report) {
  const bool decimal_commas = uses_decimal_commas(data);
  detail::LineCursor lines(data);
  Table t;
  std::vector<std::string>& names = t.names;
  std::size_t& ncols = t.ncols;
  std::int64_t first_data_line = 0;
  std::vector<double>& values = t.values;
  values.reserve(detail::safe_reserve(data.size() / 8, data.size(), 1));
  std::vector<double> row;
  const bool allow_missing = options.grid.has_value();
  bool seen_content = false;

  const std::string_view separators = decimal_commas ? ";" : detail::kCsvSeparators;
  while (auto line = lines.next()) {
    if (is_comment(*line)) continue;
    std::string_view rest = *line;
    row.clear();
    std::string bad;
    std::size_t tokens = 0;
    std::vector<std::string_view> toks;
    for (auto tok = detail::next_token(rest, separators); !tok.empty();
         tok = detail::next_token(rest, separators)) {
      if (++tokens > kMaxColumns)
        throw_format_error(path, lines.line(),
                           "more than " + std::to_string(kMaxColumns) +
                               " values on one line (not a point per line)");
      toks.push_back(tok);
      auto v = decimal_commas ? parse_decimal_comma(tok) : detail::parse_double(tok);
      if (!v) {
        if (bad.empty())
          bad =
              "column " + std::to_string(tokens) + ": non-numeric value '" + std::string(tok) + "'";
        continue;
      }
      row.push_back(*v);
    }
    const bool first = !seen_content;
    seen_content = true;
    if (first && !bad.empty()) {
      bool header = true;
      for (auto tok : toks) header = header && looks_like_name(tok);
      if (header && toks.size() >= 3) {
        for (auto tok : toks) names.emplace_back(tok);
        seen_content = false;  // the next line is still the first data line
        continue;
      }
    }
    auto reject = [&](const std::string& problem) {
      if (!options.skip_bad_lines) throw_format_error(path, lines.line(), problem);
      ++report.skipped_lines;
      detail::add_warning(report, path.string() + ": line " + std::to_string(lines.line()) +
                                      ": skipped: " + problem);
    };
    if (first && names.empty() && bad.empty() && row.size() == 1) {
      // A PTS point count: a whole number a file could hold.
      if (row[0] >= 0 && row[0] <= 1e15 && row[0] == std::floor(row[0]))
        t.count_line = static_cast<std::uint64_t>(row[0]);
      else
        reject("the count line '" + std::string(toks[0]) +
               "' is not a point count (a whole number of points)");
      continue;
    }
    if (!bad.empty()) {
      reject(bad);
      continue;
    }
    if (ncols == 0) {
      if (row.size() < 3) {
        reject("expected at least 3 columns (x y z), found " + std::to_string(row.size()));
        continue;
      }
      if (!names.empty() && names.size() != row.size()) {
        reject("header names " + std::to_string(names.size()) + " columns, this line has " +
               std::to_string(row.size()));
        continue;
      }
      ncols = row.size();
      first_data_line = lines.line();
    } else if (row.size() != ncols) {
      const bool last = lines.offset() >= data.size();
      reject("expected " + std::to_string(ncols) + " columns as on line " +
             std::to_string(first_data_line) + ", found " + std::to_string(row.size()) +
             (last && row.size() < ncols ? " (the last line is cut off; --skip-bad-lines skips it)"
                                         : ""));
      continue;
    }
    for (double v : row)
      if (!std::isfinite(v) && !allow_missing) {
        reject("non-finite value (NaN or infinity)");
        row.clear();
        break;
      }
    if (row.empty()) continue;
    values.insert(values.end(), row.begin(), row.end());
  }
  if (ncols == 0) throw_format_error(path, 0, "no points in the file");
  const std::size_t n = values.size() / ncols;
  if (t.count_line && *t.count_line != n)
    throw_format_error(path, 1,
                       "the count line says " + std::to_string(*t.count_line) +
                           " points, the file has " + std::to_string(n));
  return t;
}

// The points of the table, each column where `cols` says.
PointCloud cloud_from_table(const Table& t, const std::vector<Column>& cols) {
  const std::size_t ncols = t.ncols, n = t.values.size() / ncols;
  const std::vector<std::string>& names = t.names;
  const std::vector<double>& values = t.values;
  auto has = [&](Column c) { return std::find(cols.begin(), cols.end(), c) != cols.end(); };
  PointCloud cloud;
  cloud.positions.resize(n);
  const bool normals = has(Column::kNx) && has(Column::kNy) && has(Column::kNz);
  const bool colors = has(Column::kR) && has(Column::kG) && has(Column::kB);
  if (normals) cloud.normals.resize(n);
  if (colors) cloud.colors.resize(n);
  if (has(Column::kIntensity)) cloud.intensities.resize(n);
  std::vector<std::vector<double>*> attr_of(ncols, nullptr);
  for (std::size_t c = 0; c < ncols; ++c)
    if (cols[c] == Column::kAttr) {
      auto& v = cloud.attributes[names.empty() ? "column" + std::to_string(c + 1) : names[c]];
      v.resize(n);
      attr_of[c] = &v;
    }
  for (std::size_t i = 0; i < n; ++i) {
    const double* r = &values[i * ncols];
    for (std::size_t c = 0; c < ncols; ++c) {
      const double v = r[c];
      switch (cols[c]) {
        case Column::kX:
          cloud.positions[i].x() = v;
          break;
        case Column::kY:
          cloud.positions[i].y() = v;
          break;
        case Column::kZ:
          cloud.positions[i].z() = v;
          break;
        case Column::kNx:
          if (normals) cloud.normals[i].x() = v;
          break;
        case Column::kNy:
          if (normals) cloud.normals[i].y() = v;
          break;
        case Column::kNz:
          if (normals) cloud.normals[i].z() = v;
          break;
        case Column::kR:
          if (colors) cloud.colors[i][0] = detail::colour_byte(v);
          break;
        case Column::kG:
          if (colors) cloud.colors[i][1] = detail::colour_byte(v);
          break;
        case Column::kB:
          if (colors) cloud.colors[i][2] = detail::colour_byte(v);
          break;
        case Column::kIntensity:
          cloud.intensities[i] = static_cast<float>(v);
          break;
        case Column::kAttr:
          (*attr_of[c])[i] = v;
          break;
      }
    }
  }
  return cloud;
}

}  // namespace

PointCloud parse_xyz(const std::filesystem::path& path, std::string_view data,
                     const ReadOptions& options, ReadReport& report) {
  report.format = "xyz";
  const bool pts = detail::lower(path.extension().string()) == ".pts";
  if (data.starts_with("\xEF\xBB\xBF"))
    data.remove_prefix(3);  // the UTF-8 byte order mark Excel writes
  const Table t = read_table(path, data, options, report);
  const std::vector<Column> cols =
      t.names.empty() ? columns_by_content(t.values, t.ncols, pts) : columns_from_names(t.names);
  auto has = [&](Column c) { return std::find(cols.begin(), cols.end(), c) != cols.end(); };
  if (!has(Column::kX) || !has(Column::kY) || !has(Column::kZ))
    throw_format_error(path, 1, "the header names no x, y and z columns");
  PointCloud cloud = cloud_from_table(t, cols);
  if (options.grid) detail::apply_grid(cloud, *options.grid, path, report);
  return cloud;
}

}  // namespace c2c::io
