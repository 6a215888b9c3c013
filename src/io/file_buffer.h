// Internal to io: whole-file reading and the small parsing helpers every reader shares.
#pragma once

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace c2c::io::detail {

// Reads the whole file ("-": standard input); throws c2c::Error naming the file when it is
// missing, unreadable or empty.
std::string read_file(const std::filesystem::path& path);

// Walks a text buffer line by line, counting lines from 1 and stripping a trailing '\r'.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text, std::size_t offset = 0) : text_(text), pos_(offset) {}
  // The next line, or nullopt at the end.
  std::optional<std::string_view> next();
  std::int64_t line() const { return line_; }
  std::size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_;
  std::int64_t line_ = 0;
};

// Splits off the next token separated by blanks and by any of `separators`.
std::string_view next_token(std::string_view& rest, std::string_view separators = {});
inline constexpr std::string_view kCsvSeparators = ",;";

inline std::optional<double> parse_double(std::string_view tok) {
  double v = 0;
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || ptr != tok.data() + tok.size()) return std::nullopt;
  return v;
}

inline std::optional<std::int64_t> parse_int(std::string_view tok) {
  std::int64_t v = 0;
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || ptr != tok.data() + tok.size()) return std::nullopt;
  return v;
}

std::string lower(std::string_view s);

// Bounds a count read from a header by what the remaining bytes could hold, so that a lying
// header never causes a huge allocation before the body is read.
inline std::size_t safe_reserve(std::uint64_t count, std::size_t remaining_bytes,
                                std::size_t min_bytes_per_item) {
  const std::uint64_t cap = remaining_bytes / (min_bytes_per_item ? min_bytes_per_item : 1) + 1;
  return static_cast<std::size_t>(count < cap ? count : cap);
}

}  // namespace c2c::io::detail
