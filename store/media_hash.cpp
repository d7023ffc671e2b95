#include "store/media_hash.hpp"

#include <openssl/evp.h>

#include "swh/error.hpp"

namespace swh::store {

struct MediaHasher::Context {
  EVP_MD_CTX* md = nullptr;
  ~Context() { EVP_MD_CTX_free(md); }
};

MediaHasher::MediaHasher() : context_(std::make_unique<Context>()) {
  context_->md = EVP_MD_CTX_new();
  if (!context_->md || EVP_DigestInit_ex(context_->md, EVP_sha256(), nullptr) != 1)
    throw Error(Errc::unsupported, "OpenSSL's libcrypto offers no SHA-256", {},
                "install libssl3 (Debian) as it comes");
}

MediaHasher::~MediaHasher() = default;
MediaHasher::MediaHasher(MediaHasher&&) noexcept = default;
MediaHasher& MediaHasher::operator=(MediaHasher&&) noexcept = default;

void MediaHasher::update(std::span<const std::uint8_t> bytes) {
  EVP_DigestUpdate(context_->md, bytes.data(), bytes.size());
}

std::array<std::uint8_t, 32> MediaHasher::finish() {
  std::array<std::uint8_t, 32> digest{};
  unsigned int length = 0;
  EVP_DigestFinal_ex(context_->md, digest.data(), &length);
  return digest;
}

}  // namespace swh::store
