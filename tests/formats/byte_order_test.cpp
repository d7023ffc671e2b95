// Byte-order-explicit loads and stores, the one decoder the file codecs share.
#include "formats/byte_order.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

namespace swh::formats {
namespace {

TEST(ByteOrder, LoadsBothOrders) {
  const std::array<std::uint8_t, 8> bytes = {0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x88};
  EXPECT_EQ(load_u16(bytes.data(), ByteOrder::little), 0x0201);
  EXPECT_EQ(load_u16(bytes.data(), ByteOrder::big), 0x0102);
  EXPECT_EQ(load_u32(bytes.data(), ByteOrder::little), 0x04030201u);
  EXPECT_EQ(load_u32(bytes.data(), ByteOrder::big), 0x01020304u);
  EXPECT_EQ(load_u64(bytes.data(), ByteOrder::little), 0x8807060504030201ull);
  EXPECT_EQ(load_u64(bytes.data(), ByteOrder::big), 0x0102030405060788ull);
}

TEST(ByteOrder, LoadsIeeeFloats) {
  const std::array<std::uint8_t, 4> big = {0x3f, 0x80, 0x00, 0x00};
  const std::array<std::uint8_t, 4> little = {0x00, 0x00, 0xc0, 0xbf};
  EXPECT_EQ(load_f32(big.data(), ByteOrder::big), 1.0f);
  EXPECT_EQ(load_f32(little.data(), ByteOrder::little), -1.5f);
}

TEST(ByteOrder, StoresWhatItLoads) {
  for (ByteOrder order : {ByteOrder::little, ByteOrder::big}) {
    std::array<std::uint8_t, 8> bytes{};
    store<std::uint64_t>(0xfedcba9876543210ull, bytes.data(), order);
    EXPECT_EQ(load_u64(bytes.data(), order), 0xfedcba9876543210ull);
    store<std::uint16_t>(0xabcd, bytes.data(), order);
    EXPECT_EQ(load_u16(bytes.data(), order), 0xabcd);
    EXPECT_EQ(bytes[0], order == ByteOrder::little ? 0xcd : 0xab);
  }
}

}  // namespace
}  // namespace swh::formats
