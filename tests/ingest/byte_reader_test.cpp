// Byte-order-explicit reads and truncation errors with byte offsets.
#include "ingest/byte_reader.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "core/error.hpp"

namespace swh::ingest {
namespace {

TEST(ByteReader, ReadsBothByteOrders) {
  std::vector<std::uint8_t> bytes = {0x01, 0x02, 0x03, 0x04, 0x3f, 0x80, 0x00,
                                     0x00, 0x00, 0x00, 0x80, 0x3f, 0xff, 0xfe};
  ByteReader r(bytes, "mem");
  EXPECT_EQ(r.u16(ByteOrder::little, "a"), 0x0201);
  EXPECT_EQ(r.u16(ByteOrder::big, "b"), 0x0304);
  EXPECT_EQ(r.f32(ByteOrder::big, "c"), 1.0f);
  EXPECT_EQ(r.f32(ByteOrder::little, "d"), 1.0f);
  EXPECT_EQ(r.i16(ByteOrder::little, "e"), -257);
  EXPECT_EQ(r.remaining(), 0u);
  r.seek(0, "start");
  EXPECT_EQ(r.u32(ByteOrder::little, "f"), 0x04030201u);
  r.seek(0, "start");
  EXPECT_EQ(r.u32(ByteOrder::big, "g"), 0x01020304u);
  EXPECT_EQ(r.i8("h"), 0x3f);
  EXPECT_EQ(r.u64(ByteOrder::big, "i"), 0x8000000000803fffULL);
}

TEST(ByteReader, TruncationNamesFileOffsetAndWhat) {
  std::vector<std::uint8_t> bytes(10);
  ByteReader r(bytes, "take7.c3d");
  r.skip(8, "the header");
  try {
    r.u32(ByteOrder::little, "the first parameter block");
    FAIL() << "read past the end";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::format_error);
    EXPECT_EQ(e.where().source, "take7.c3d");
    EXPECT_EQ(e.where().byte_offset, 8u);
    EXPECT_NE(std::string(e.what()).find("the first parameter block needs 4 byte(s) but only 2"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(r.offset(), 8u) << "a failed read does not move the cursor";
  EXPECT_THROW(r.seek(11, "the data section"), Error);
  EXPECT_THROW(r.bytes(3, "a block"), Error);
  EXPECT_EQ(r.bytes(2, "a block").size(), 2u);
}

}  // namespace
}  // namespace swh::ingest
