// Spelling out what a performer says for numbers, ordinals, years, money and abbreviations.
#include "align/normalise.hpp"

#include <gtest/gtest.h>

namespace swh::align {
namespace {

using Words = std::vector<std::string>;

TEST(Normalise, Numbers) {
  EXPECT_EQ(spoken_words("7"), (Words{"seven"}));
  EXPECT_EQ(spoken_words("21"), (Words{"twenty", "one"}));
  EXPECT_EQ(spoken_words("105"), (Words{"one", "hundred", "five"}));
  EXPECT_EQ(spoken_words("3000"), (Words{"three", "thousand"}));
  EXPECT_EQ(spoken_words("1000001"), (Words{"one", "million", "one"}));
  EXPECT_EQ(spoken_words("3.25"), (Words{"three", "point", "two", "five"}));
}

TEST(Normalise, YearsOrdinalsMoneyPercent) {
  EXPECT_EQ(spoken_words("1999"), (Words{"nineteen", "ninety", "nine"}));
  EXPECT_EQ(spoken_words("1905"), (Words{"nineteen", "oh", "five"}));
  EXPECT_EQ(spoken_words("2024"), (Words{"twenty", "twenty", "four"}));
  EXPECT_EQ(spoken_words("2000"), (Words{"two", "thousand"}));
  EXPECT_EQ(spoken_words("1st"), (Words{"first"}));
  EXPECT_EQ(spoken_words("22nd"), (Words{"twenty", "second"}));
  EXPECT_EQ(spoken_words("12th"), (Words{"twelfth"}));
  EXPECT_EQ(spoken_words("40th"), (Words{"fortieth"}));
  EXPECT_EQ(spoken_words("1990s"), (Words{"nineteen", "nineties"}));
  EXPECT_EQ(spoken_words("$5"), (Words{"five", "dollars"}));
  EXPECT_EQ(spoken_words("20%"), (Words{"twenty", "percent"}));
}

TEST(Normalise, AbbreviationsAndPlainWords) {
  EXPECT_EQ(spoken_words("dr"), (Words{"doctor"}));
  EXPECT_EQ(spoken_words("mr"), (Words{"mister"}));
  EXPECT_EQ(spoken_words("don't"), (Words{"don't"}));
  EXPECT_EQ(spoken_words("am"), (Words{"am"})) << "a word, not a time of day";
}

TEST(Normalise, TokensKeepTheirWrittenWord) {
  std::vector<AlignedToken> tokens = alignment_tokens("Room 21, Dr. Who!");
  ASSERT_EQ(tokens.size(), 5u);
  EXPECT_EQ(tokens[1].token, "twenty");
  EXPECT_EQ(tokens[2].token, "one");
  EXPECT_EQ(tokens[2].display, "21,");
  EXPECT_EQ(tokens[1].word, tokens[2].word);
  EXPECT_EQ(tokens[3].token, "doctor");
  EXPECT_EQ(tokens[4].display, "Who!");
}

}  // namespace
}  // namespace swh::align
