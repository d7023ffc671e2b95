// SHA-256 against the FIPS 180-4 example vectors.
#include "core/sha256.hpp"

#include <gtest/gtest.h>

namespace swh {
namespace {

TEST(Sha256, FipsExampleVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, MillionAsInPiecesOfEverySize) {
  std::string block(1000, 'a');
  Sha256 whole;
  for (int i = 0; i < 1000; ++i) whole.update(block);
  EXPECT_EQ(to_hex(whole.finish()),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Feeding in ragged pieces gives the same digest as one piece.
  std::string text(200, 'x');
  for (std::size_t i = 0; i < text.size(); ++i) text[i] = static_cast<char>('a' + i % 26);
  for (std::size_t cut = 0; cut <= text.size(); cut += 13) {
    Sha256 split;
    split.update(std::string_view(text).substr(0, cut));
    split.update(std::string_view(text).substr(cut));
    EXPECT_EQ(to_hex(split.finish()), sha256_hex(text)) << cut;
  }
}

}  // namespace
}  // namespace swh
