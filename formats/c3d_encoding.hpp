// Number encodings of the three C3D processor types, shared by the C3D reader and writer.
// Intel: little-endian integers, IEEE floats. DEC: little-endian integers, VAX F_floating.
// SGI/MIPS: big-endian integers and IEEE floats.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "formats/byte_order.hpp"
#include "formats/c3d.hpp"

namespace swh::formats::c3d_detail {

constexpr std::size_t kBlock = 512;
constexpr std::uint8_t kMagic = 0x50;  // byte 2 of the header and of the parameter header
constexpr int kEventKey = 12345;       // header words 148 and 150 when their sections are used

inline ByteOrder byte_order(C3dProcessor processor) {
  return processor == C3dProcessor::mips ? ByteOrder::big : ByteOrder::little;
}

inline std::uint16_t load_u16(const std::uint8_t* p, C3dProcessor processor) {
  return formats::load_u16(p, byte_order(processor));
}

inline std::int16_t load_i16(const std::uint8_t* p, C3dProcessor processor) {
  return static_cast<std::int16_t>(load_u16(p, processor));
}

inline void store_u16(std::uint16_t value, std::uint8_t* p, C3dProcessor processor) {
  store<std::uint16_t>(value, p, byte_order(processor));
}

// VAX F_floating as stored by a DEC machine: the bytes b0 b1 b2 b3 are two little-endian 16-bit
// words, the first holding sign, exponent and the top of the mantissa. Reassembled into IEEE
// bit order the value reads 4 times too large: VAX has an excess-128 exponent and a 0.1f
// mantissa where IEEE has excess-127 and 1.f. Exponent 0 is zero, or with the sign set, the
// "reserved operand", read as NaN.
inline float load_vax(const std::uint8_t* p) {
  std::uint32_t bits = std::uint32_t{p[1]} << 24 | std::uint32_t{p[0]} << 16 |
                       std::uint32_t{p[3]} << 8 | std::uint32_t{p[2]};
  if (((bits >> 23) & 0xff) == 0) {
    return (bits >> 31) ? std::numeric_limits<float>::quiet_NaN() : 0.0f;
  }
  return std::bit_cast<float>(bits) * 0.25f;
}

inline void store_vax(float value, std::uint8_t* p) {
  std::uint32_t bits = 0;
  if (std::isfinite(value) && std::fabs(value) >= std::numeric_limits<float>::min()) {
    float scaled = value * 4.0f;
    if (!std::isfinite(scaled)) scaled = std::copysign(std::numeric_limits<float>::max(), value);
    bits = std::bit_cast<std::uint32_t>(scaled);
  } else if (std::isnan(value)) {
    bits = 0x80000000u;  // the reserved operand
  }
  p[1] = static_cast<std::uint8_t>(bits >> 24);
  p[0] = static_cast<std::uint8_t>(bits >> 16);
  p[3] = static_cast<std::uint8_t>(bits >> 8);
  p[2] = static_cast<std::uint8_t>(bits);
}

inline float load_float(const std::uint8_t* p, C3dProcessor processor) {
  if (processor == C3dProcessor::dec) return load_vax(p);
  return load_f32(p, byte_order(processor));
}

inline void store_float(float value, std::uint8_t* p, C3dProcessor processor) {
  if (processor == C3dProcessor::dec) {
    store_vax(value, p);
    return;
  }
  store<std::uint32_t>(std::bit_cast<std::uint32_t>(value), p, byte_order(processor));
}

}  // namespace swh::formats::c3d_detail
