// Script-line words: display text kept, alignment tokens cleaned.
#include "align/script_words.hpp"

#include <gtest/gtest.h>

namespace swh::align {
namespace {

TEST(ScriptWords, StripsOuterPunctuationAndLowers) {
  auto words = split_script_words("Ow, dude!  You still don't \"get\" it... -- x-ray");
  std::vector<std::string> display, tokens;
  for (const auto& w : words) {
    display.push_back(w.display);
    tokens.push_back(w.token);
  }
  EXPECT_EQ(display, (std::vector<std::string>{"Ow,", "dude!", "You", "still", "don't", "\"get\"",
                                               "it...", "x-ray"}));
  EXPECT_EQ(tokens, (std::vector<std::string>{"ow", "dude", "you", "still", "don't", "get", "it",
                                              "x-ray"}));
}

TEST(ScriptWords, KeepsNonAsciiLettersAndDropsTypographicPunctuation) {
  auto words = split_script_words("«Café» — naïve… don’t “quote”");
  std::vector<std::string> tokens;
  for (const auto& w : words) tokens.push_back(w.token);
  EXPECT_EQ(tokens, (std::vector<std::string>{"café", "naïve", "don't", "quote"}));
  EXPECT_EQ(words[0].display, "«Café»");
}

TEST(ScriptWords, EmptyAndPunctuationOnly) {
  EXPECT_TRUE(split_script_words("").empty());
  EXPECT_TRUE(split_script_words("  ... -- !  ").empty());
}

}  // namespace
}  // namespace swh::align
