// The alignment JSON `swh align --json` writes is what `swh align eval` reads back: the same
// words at the same times, each with its written form; anything else is refused by name.
#include "align/alignment_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::align {
namespace {

using AlignmentJson = swh::testing::TempFolderTest;

Alignment two_words() {
  Alignment a;
  a.words.push_back({"twenty",
                     "twenty(2)",
                     "T W EH N IY",
                     0.12,
                     0.48,
                     1.5,
                     {{"T", 0.12, 0.2},
                      {"W", 0.2, 0.26},
                      {"EH", 0.26, 0.34},
                      {"N", 0.34, 0.4},
                      {"IY", 0.4, 0.48}}});
  a.words.push_back({"one", "one", "W AH N", 0.5, 0.81, 9.0, {}});
  a.duration_s = 1.2;
  a.suspect = true;
  a.suspect_words = {1};
  return a;
}

TEST_F(AlignmentJson, WordsReadBackAsWritten) {
  const Alignment a = two_words();
  const nlohmann::json j = alignment_json(a, alignment_tokens("21"));
  EXPECT_EQ(j["words"][0]["display"], "21");  // a number's words keep the written number
  EXPECT_EQ(j["words"][0]["phones"].size(), 5u);
  EXPECT_EQ(j["suspect_words"], nlohmann::json::array({"one"}));
  const std::vector<TimedLabel> labels = alignment_json_labels(write("a.json", j.dump()));
  ASSERT_EQ(labels.size(), 2u);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EXPECT_EQ(labels[i].label, a.words[i].token);
    EXPECT_DOUBLE_EQ(labels[i].start_s, a.words[i].start_s);
    EXPECT_DOUBLE_EQ(labels[i].end_s, a.words[i].end_s);
  }
}

TEST_F(AlignmentJson, OtherJsonIsRefusedWithItsPath) {
  for (const char* text :
       {"{\"take\": 1}", "[1, 2]", "not json", "{\"words\": [3]}", "{\"words\": \"twenty\"}"}) {
    const std::string file = write("other.json", text);
    try {
      alignment_json_labels(file);
      ADD_FAILURE() << text << " was read";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), Errc::parse_error) << text;
      EXPECT_NE(std::string(e.what()).find("other.json"), std::string::npos) << e.what();
    }
  }
}

TEST(BoundaryErrorsJson, CountsTheBoundariesPaired) {
  const BoundaryErrors e = compare_boundaries({{"a", 0, 1}, {"b", 1, 2}}, {{"a", 0, 1.01}});
  const nlohmann::json j = e;
  EXPECT_EQ(j["words"], 1);
  EXPECT_EQ(j["unmatched"], 1);
  EXPECT_EQ(j["boundaries"], 2);
  EXPECT_DOUBLE_EQ(j["within_25ms"].get<double>(), 1.0);
}

}  // namespace
}  // namespace swh::align
