// The store's media hash (OpenSSL's EVP) gives the digest of swh's own SHA-256 — the one the game
// and the grammar's edge ids use — for every length around the block boundaries, for data fed in
// odd pieces, and for a real recording.
#include "store/media_hash.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/random.hpp"
#include "core/sha256.hpp"

namespace swh::store {
namespace {

std::vector<std::uint8_t> random_bytes(std::size_t n, std::uint64_t seed) {
  Random random(seed);
  std::vector<std::uint8_t> out(n);
  for (std::uint8_t& b : out) b = static_cast<std::uint8_t>(random.next());
  return out;
}

TEST(MediaHash, SameDigestAsSwhsOwn) {
  for (std::size_t n : {0, 1, 3, 55, 56, 63, 64, 65, 119, 120, 128, 1000, 65536, 1 << 20}) {
    const std::vector<std::uint8_t> bytes = random_bytes(n, n + 1);
    Sha256 own;
    own.update(bytes);
    MediaHasher media;
    // In pieces of changing size, as a file is read.
    for (std::size_t at = 0, piece = 1; at < n; at += piece, piece = piece * 3 % 1021 + 1)
      media.update(std::span(bytes).subspan(at, std::min(piece, n - at)));
    EXPECT_EQ(to_hex(media.finish()), to_hex(own.finish())) << n << " bytes";
  }
  MediaHasher empty;
  EXPECT_EQ(to_hex(empty.finish()),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(MediaHash, RealRecording) {
  const std::string path = SWH_SHARED_FIXTURES "/bwf/sounddevices_A101_1.WAV";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  MediaHasher media;
  media.update(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  EXPECT_EQ(to_hex(media.finish()), sha256_hex(bytes));
}

}  // namespace
}  // namespace swh::store
