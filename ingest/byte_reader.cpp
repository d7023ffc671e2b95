// Bounds-checked, byte-order-explicit reads.
#include "ingest/byte_reader.hpp"

#include <bit>

#include "core/error.hpp"

namespace swh::ingest {

ByteReader::ByteReader(std::span<const std::uint8_t> bytes, std::string source)
    : bytes_(bytes), source_(std::move(source)) {}

void ByteReader::require(std::size_t count, const char* what) const {
  if (count <= remaining()) return;
  ErrorPosition where;
  where.source = source_;
  where.byte_offset = offset_;
  throw Error(Errc::format_error,
              std::string("reading ") + what + " needs " + std::to_string(count) +
                  " byte(s) but only " + std::to_string(remaining()) + " remain of " +
                  std::to_string(bytes_.size()),
              where, "the file is truncated or its header points past its end");
}

void ByteReader::seek(std::size_t offset, const char* what) {
  if (offset > bytes_.size()) {
    ErrorPosition where;
    where.source = source_;
    where.byte_offset = offset_;
    throw Error(Errc::format_error,
                std::string(what) + " is said to start at byte " + std::to_string(offset) +
                    ", past the end of the " + std::to_string(bytes_.size()) + "-byte file",
                where, "the file is truncated or its header is corrupt");
  }
  offset_ = offset;
}

void ByteReader::skip(std::size_t count, const char* what) {
  require(count, what);
  offset_ += count;
}

std::uint64_t ByteReader::unsigned_value(std::size_t width, ByteOrder order, const char* what) {
  require(width, what);
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < width; ++i) {
    std::size_t index = order == ByteOrder::little ? width - 1 - i : i;
    value = (value << 8) | bytes_[offset_ + index];
  }
  offset_ += width;
  return value;
}

std::uint8_t ByteReader::u8(const char* what) {
  return static_cast<std::uint8_t>(unsigned_value(1, ByteOrder::little, what));
}
std::int8_t ByteReader::i8(const char* what) {
  return static_cast<std::int8_t>(u8(what));
}
std::uint16_t ByteReader::u16(ByteOrder order, const char* what) {
  return static_cast<std::uint16_t>(unsigned_value(2, order, what));
}
std::int16_t ByteReader::i16(ByteOrder order, const char* what) {
  return static_cast<std::int16_t>(u16(order, what));
}
std::uint32_t ByteReader::u32(ByteOrder order, const char* what) {
  return static_cast<std::uint32_t>(unsigned_value(4, order, what));
}
std::int32_t ByteReader::i32(ByteOrder order, const char* what) {
  return static_cast<std::int32_t>(u32(order, what));
}
std::uint64_t ByteReader::u64(ByteOrder order, const char* what) {
  return unsigned_value(8, order, what);
}
float ByteReader::f32(ByteOrder order, const char* what) {
  return std::bit_cast<float>(u32(order, what));
}

std::span<const std::uint8_t> ByteReader::bytes(std::size_t count, const char* what) {
  require(count, what);
  auto view = bytes_.subspan(offset_, count);
  offset_ += count;
  return view;
}

}  // namespace swh::ingest
