#include "store/media_hash.hpp"

#include <openssl/evp.h>

#include "swh/error.hpp"

namespace swh::store {

void MediaHasher::Free::operator()(evp_md_ctx_st* context) const {
  EVP_MD_CTX_free(context);
}

MediaHasher::MediaHasher() : context_(EVP_MD_CTX_new()) {
  if (!context_ || EVP_DigestInit_ex(context_.get(), EVP_sha256(), nullptr) != 1)
    throw Error(Errc::unsupported, "OpenSSL's libcrypto offers no SHA-256", {},
                "install libssl3 (Debian) as it comes");
}

void MediaHasher::update(std::span<const std::uint8_t> bytes) {
  EVP_DigestUpdate(context_.get(), bytes.data(), bytes.size());
}

std::array<std::uint8_t, 32> MediaHasher::finish() {
  std::array<std::uint8_t, 32> digest{};
  unsigned int length = 0;
  EVP_DigestFinal_ex(context_.get(), digest.data(), &length);
  return digest;
}

}  // namespace swh::store
