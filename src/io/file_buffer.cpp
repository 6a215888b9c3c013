#include "file_buffer.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>

#include "c2c/core/error.h"

namespace c2c::io::detail {

std::string read_file(const std::filesystem::path& path) {
  if (path == "-") {  // standard input, as pipelines from other tools give it
    std::string data{std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>()};
    if (std::cin.bad()) throw Error(ErrorCode::kIo, "-: reading standard input failed");
    if (data.empty()) throw Error(ErrorCode::kFormat, "-: standard input is empty");
    return data;
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error(ErrorCode::kFileNotFound, path.string() + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorCode::kIo, path.string() + ": is a directory, not a scan file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path.string() + ": cannot open: " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size <= 0) throw Error(ErrorCode::kFormat, path.string() + ": file is empty");
  std::string data(static_cast<std::size_t>(size), '\0');
  if (!in.read(data.data(), size))
    throw Error(ErrorCode::kIo, path.string() + ": read failed: " + std::strerror(errno));
  return data;
}

std::optional<std::string_view> LineCursor::next() {
  if (pos_ >= text_.size()) return std::nullopt;
  std::size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  std::string_view line = text_.substr(pos_, end - pos_);
  pos_ = end + 1;
  ++line_;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

std::string_view next_token(std::string_view& rest, std::string_view separators) {
  auto is_sep = [separators](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v' ||
           separators.find(c) != std::string_view::npos;
  };
  std::size_t i = 0;
  while (i < rest.size() && is_sep(rest[i])) ++i;
  std::size_t j = i;
  while (j < rest.size() && !is_sep(rest[j])) ++j;
  std::string_view tok = rest.substr(i, j - i);
  rest.remove_prefix(j);
  return tok;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace c2c::io::detail
