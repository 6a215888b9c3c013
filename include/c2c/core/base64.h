// Base64 (RFC 4648, with padding) of raw bytes, for binary arrays inside JSON and HTML.
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace c2c {

std::string base64_encode(const void* data, std::size_t bytes);
// nullopt when `text` is not base64.
std::optional<std::vector<std::uint8_t>> base64_decode(std::string_view text);

// A vector of trivially copyable values as base64 of its bytes (little-endian machines).
template <class T>
std::string base64_of(const std::vector<T>& values) {
  return base64_encode(values.data(), values.size() * sizeof(T));
}
// ... and back; nullopt when not base64 or not a whole number of values.
template <class T>
std::optional<std::vector<T>> values_of_base64(std::string_view text) {
  const auto bytes = base64_decode(text);
  if (!bytes || bytes->size() % sizeof(T)) return std::nullopt;
  std::vector<T> out(bytes->size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), bytes->data(), bytes->size());
  return out;
}

}  // namespace c2c
