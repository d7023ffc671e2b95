// A bounds-checked cursor over the bytes of a binary file (C3D, WAV chunks), reading integers
// and IEEE floats in an explicit byte order. Every read past the end throws swh::Error naming
// the file and byte offset, so a truncated file is an error and never an out-of-bounds read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace swh::ingest {

enum class ByteOrder { little, big };

class ByteReader {
 public:
  // `source` names the file in errors. The bytes must outlive the reader.
  ByteReader(std::span<const std::uint8_t> bytes, std::string source);

  std::size_t offset() const { return offset_; }
  std::size_t size() const { return bytes_.size(); }
  std::size_t remaining() const { return bytes_.size() - offset_; }
  const std::string& source() const { return source_; }

  // Moves to an absolute offset; `what` says why, for the error ("the parameter section").
  void seek(std::size_t offset, const char* what);
  void skip(std::size_t count, const char* what);

  std::uint8_t u8(const char* what);
  std::int8_t i8(const char* what);
  std::uint16_t u16(ByteOrder order, const char* what);
  std::int16_t i16(ByteOrder order, const char* what);
  std::uint32_t u32(ByteOrder order, const char* what);
  std::int32_t i32(ByteOrder order, const char* what);
  std::uint64_t u64(ByteOrder order, const char* what);
  float f32(ByteOrder order, const char* what);  // IEEE 754 binary32
  std::span<const std::uint8_t> bytes(std::size_t count, const char* what);

 private:
  void require(std::size_t count, const char* what) const;
  std::uint64_t unsigned_value(std::size_t width, ByteOrder order, const char* what);

  std::span<const std::uint8_t> bytes_;
  std::string source_;
  std::size_t offset_ = 0;
};

}  // namespace swh::ingest
