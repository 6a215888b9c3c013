#include "c2c/io/labels_file.h"

#include <charconv>
#include <fstream>
#include <string>
#include <string_view>

#include "c2c/core/error.h"
#include "c2c/io/atomic_file.h"

namespace c2c::io {

void write_labels(const std::filesystem::path& path, std::span<const int> labels) {
  AtomicFile out(path);
  for (const int l : labels) out.stream() << l << '\n';
  out.commit();
}

std::vector<int> read_labels(const std::filesystem::path& path, int column) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error(ErrorCode::kFileNotFound, path.string() + ": no such file");
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path.string() + ": cannot open");
  std::vector<int> out;
  std::string line;
  for (std::int64_t n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::string_view rest(line);
    int value = 0;
    for (int c = 0; c <= column; ++c) {
      const std::size_t start = rest.find_first_not_of(" \t\r");
      if (start == std::string_view::npos)
        throw_format_error(path, n, "expected an integer in column " + std::to_string(column + 1));
      rest.remove_prefix(start);
      const auto [end, err] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
      const std::size_t used = static_cast<std::size_t>(end - rest.data());
      if (err == std::errc::result_out_of_range)
        throw_format_error(path, n,
                           "column " + std::to_string(c + 1) + ": the integer is out of range");
      if (err != std::errc() || (used < rest.size() && std::string_view(" \t\r").find(rest[used]) ==
                                                           std::string_view::npos))
        throw_format_error(path, n, "column " + std::to_string(c + 1) + " is not an integer");
      rest.remove_prefix(used);
    }
    out.push_back(value);
  }
  if (in.bad()) throw Error(ErrorCode::kIo, path.string() + ": read failed");
  return out;
}

}  // namespace c2c::io
