// The one decoder of fixed-width integers in files: loads and stores in a stated byte order
// (C3D's processors and RIFF's little-endian chunks). Callers check
// their bounds; these only move bytes.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

namespace swh::formats {

enum class ByteOrder { little, big };

template <typename Unsigned>
Unsigned load(const std::uint8_t* p, ByteOrder order) {
  Unsigned value = 0;
  for (std::size_t i = 0; i < sizeof(Unsigned); ++i) {
    const std::size_t byte = order == ByteOrder::little ? i : sizeof(Unsigned) - 1 - i;
    value = static_cast<Unsigned>(value | static_cast<Unsigned>(Unsigned{p[byte]} << (8 * i)));
  }
  return value;
}

template <typename Unsigned>
void store(Unsigned value, std::uint8_t* p, ByteOrder order) {
  for (std::size_t i = 0; i < sizeof(Unsigned); ++i) {
    const std::size_t byte = order == ByteOrder::little ? i : sizeof(Unsigned) - 1 - i;
    p[byte] = static_cast<std::uint8_t>(value >> (8 * i));
  }
}

inline std::uint16_t load_u16(const std::uint8_t* p, ByteOrder order) {
  return load<std::uint16_t>(p, order);
}
inline std::uint32_t load_u32(const std::uint8_t* p, ByteOrder order) {
  return load<std::uint32_t>(p, order);
}
inline std::uint64_t load_u64(const std::uint8_t* p, ByteOrder order) {
  return load<std::uint64_t>(p, order);
}
inline float load_f32(const std::uint8_t* p, ByteOrder order) {  // IEEE 754 binary32
  return std::bit_cast<float>(load_u32(p, order));
}

}  // namespace swh::formats
