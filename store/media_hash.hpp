// SHA-256 of raw media through OpenSSL 3's EVP, which uses the CPU's SHA extensions where it has
// them: the store hashes every byte it copies in, and a capture day is hundreds of gigabytes.
// The same digest as core/sha256.hpp (tests compare them), which stays the one the game's
// library uses, so that the game never links OpenSSL.
//
//   MediaHasher hasher;
//   hasher.update(block);            // as the file is read
//   std::string id = to_hex(hasher.finish());
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>

namespace swh::store {

class MediaHasher {
 public:
  MediaHasher();  // throws swh::Error (unsupported) when OpenSSL offers no SHA-256
  ~MediaHasher();
  MediaHasher(MediaHasher&&) noexcept;
  MediaHasher& operator=(MediaHasher&&) noexcept;

  void update(std::span<const std::uint8_t> bytes);
  std::array<std::uint8_t, 32> finish();  // the hasher must not be used afterwards

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

}  // namespace swh::store
