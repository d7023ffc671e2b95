// Spoken forms of written words.
#include "core/text.hpp"

#include <gtest/gtest.h>

namespace swh {
namespace {

TEST(SpokenForm, StripsOuterPunctuationKeepsInner) {
  EXPECT_EQ(spoken_form("Ow,"), "ow");
  EXPECT_EQ(spoken_form("dude!"), "dude");
  EXPECT_EQ(spoken_form("\"get\""), "get");
  EXPECT_EQ(spoken_form("don't"), "don't");
  EXPECT_EQ(spoken_form("don’t"), "don't");
  EXPECT_EQ(spoken_form("x-ray."), "x-ray");
  EXPECT_EQ(spoken_form("«Café»"), "café");
  EXPECT_EQ(spoken_form("naïve…"), "naïve");
  EXPECT_EQ(spoken_form("—"), "");
  EXPECT_EQ(spoken_form("..."), "");
  EXPECT_EQ(spoken_form("50%"), "50");
}

TEST(TextColumn, CountsCharactersNotBytes) {
  EXPECT_EQ(column_after("Frame → ε"), 10);
  EXPECT_EQ(column_after(""), 1);
  EXPECT_EQ(column_after("ab"), 3);
}

}  // namespace
}  // namespace swh
