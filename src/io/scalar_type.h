// Internal to io: the binary scalar types PLY and PCD declare, and decoding one value from bytes.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>

namespace c2c::io::detail {

enum class Scalar : std::uint8_t { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };

inline std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::kI8:
    case Scalar::kU8:
      return 1;
    case Scalar::kI16:
    case Scalar::kU16:
      return 2;
    case Scalar::kI32:
    case Scalar::kU32:
    case Scalar::kF32:
      return 4;
    case Scalar::kF64:
      return 8;
  }
  return 0;
}

inline bool scalar_is_float(Scalar s) { return s == Scalar::kF32 || s == Scalar::kF64; }

template <typename T>
T load(const char* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if (swap) {
    if constexpr (sizeof(T) == 2) {
      auto u = std::bit_cast<std::uint16_t>(v);
      v = std::bit_cast<T>(static_cast<std::uint16_t>((u >> 8) | (u << 8)));
    } else if constexpr (sizeof(T) == 4) {
      v = std::bit_cast<T>(__builtin_bswap32(std::bit_cast<std::uint32_t>(v)));
    } else if constexpr (sizeof(T) == 8) {
      v = std::bit_cast<T>(__builtin_bswap64(std::bit_cast<std::uint64_t>(v)));
    }
  }
  return v;
}

// A little-endian value at p (LAS, binary STL, the sizes of a compressed PCD body).
template <typename T>
T load_le(const char* p) {
  return load<T>(p, std::endian::native == std::endian::big);
}

// Decodes one value of type s at p; swap is true when the data's byte order differs from ours.
inline double decode(Scalar s, const char* p, bool swap) {
  switch (s) {
    case Scalar::kI8:
      return static_cast<std::int8_t>(*p);
    case Scalar::kU8:
      return static_cast<std::uint8_t>(*p);
    case Scalar::kI16:
      return load<std::int16_t>(p, swap);
    case Scalar::kU16:
      return load<std::uint16_t>(p, swap);
    case Scalar::kI32:
      return load<std::int32_t>(p, swap);
    case Scalar::kU32:
      return load<std::uint32_t>(p, swap);
    case Scalar::kF32:
      return load<float>(p, swap);
    case Scalar::kF64:
      return load<double>(p, swap);
  }
  return 0;
}

// PLY type names (both the 1.0 names and the sized aliases).
inline std::optional<Scalar> ply_scalar(std::string_view name) {
  if (name == "char" || name == "int8") return Scalar::kI8;
  if (name == "uchar" || name == "uint8") return Scalar::kU8;
  if (name == "short" || name == "int16") return Scalar::kI16;
  if (name == "ushort" || name == "uint16") return Scalar::kU16;
  if (name == "int" || name == "int32") return Scalar::kI32;
  if (name == "uint" || name == "uint32") return Scalar::kU32;
  if (name == "float" || name == "float32") return Scalar::kF32;
  if (name == "double" || name == "float64") return Scalar::kF64;
  return std::nullopt;
}

}  // namespace c2c::io::detail
