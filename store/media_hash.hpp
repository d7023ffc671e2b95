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

struct evp_md_ctx_st;  // OpenSSL's EVP_MD_CTX, kept out of the header

namespace swh::store {

class MediaHasher {
 public:
  MediaHasher();  // throws swh::Error (unsupported) when OpenSSL offers no SHA-256

  void update(std::span<const std::uint8_t> bytes);
  std::array<std::uint8_t, 32> finish();  // the hasher must not be used afterwards

 private:
  struct Free {
    void operator()(evp_md_ctx_st* context) const;
  };
  std::unique_ptr<evp_md_ctx_st, Free> context_;
};

}  // namespace swh::store
