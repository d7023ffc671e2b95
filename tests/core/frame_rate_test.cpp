// Frame-rate parsing, naming and the rates for which SMPTE timecode exists.
#include "core/frame_rate.hpp"

#include <gtest/gtest.h>

#include "swh/error.hpp"

namespace swh {
namespace {

struct RateRow {
  const char* text;
  std::int64_t num, den;
  bool drop;
  const char* name;
  friend void PrintTo(const RateRow& row, std::ostream* out) { *out << row.text; }
};

class FrameRateParse : public ::testing::TestWithParam<RateRow> {};

TEST_P(FrameRateParse, ReadsAsWritten) {
  const RateRow& row = GetParam();
  FrameRate rate = FrameRate::parse(row.text);
  EXPECT_EQ(rate.fps, Rational::of(row.num, row.den)) << row.text;
  EXPECT_EQ(rate.drop_frame, row.drop) << row.text;
  EXPECT_EQ(rate.name(), row.name) << row.text;
  EXPECT_EQ(FrameRate::parse(rate.name()), rate) << "the canonical name reads back";
}

INSTANTIATE_TEST_SUITE_P(
    Rows, FrameRateParse,
    ::testing::Values(RateRow{"23.976", 24000, 1001, false, "23.976"},
                      RateRow{"23.98", 24000, 1001, false, "23.976"},
                      RateRow{"24000/1001", 24000, 1001, false, "23.976"},
                      RateRow{"24", 24, 1, false, "24"}, RateRow{"25", 25, 1, false, "25"},
                      RateRow{"25fps", 25, 1, false, "25"},
                      RateRow{"29.97df", 30000, 1001, true, "29.97df"},
                      RateRow{"29.97 DF", 30000, 1001, true, "29.97df"},
                      RateRow{"29.97-drop", 30000, 1001, true, "29.97df"},
                      RateRow{"29.97ndf", 30000, 1001, false, "29.97ndf"},
                      RateRow{"29.97 ND", 30000, 1001, false, "29.97ndf"},
                      RateRow{"30000/1001df", 30000, 1001, true, "29.97df"},
                      RateRow{"30", 30, 1, false, "30"}, RateRow{"30.0", 30, 1, false, "30"},
                      RateRow{"50", 50, 1, false, "50"},
                      RateRow{"59.94df", 60000, 1001, true, "59.94df"},
                      RateRow{"59.94ndf", 60000, 1001, false, "59.94ndf"},
                      RateRow{"60", 60, 1, false, "60"}, RateRow{"120", 120, 1, false, "120"},
                      RateRow{"119.88", 120000, 1001, false, "120000/1001"}));

TEST(FrameRate, BareNtscThirtyAndSixtyAreAmbiguous) {
  for (const char* text : {"29.97", "59.94", "30000/1001", "60000/1001"}) {
    try {
      FrameRate::parse(text);
      ADD_FAILURE() << text << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), Errc::parse_error);
      EXPECT_NE(e.message().find("ambiguous"), std::string::npos) << e.what();
      EXPECT_NE(e.hint().find("df"), std::string::npos) << e.what();
    }
  }
}

TEST(FrameRate, RefusesRatesWithoutTimecode) {
  for (const char* text :
       {"", "fast", "12.5", "0", "-25", "1001", "25xyz", "30df", "25df", "23.976df", "1/0"}) {
    EXPECT_THROW(FrameRate::parse(text), Error) << text;
  }
}

TEST(FrameRate, NominalAndDroppedLabels) {
  EXPECT_EQ(rates::fps23_976.nominal(), 24);
  EXPECT_EQ(rates::fps29_97_df.nominal(), 30);
  EXPECT_EQ(rates::fps29_97_df.dropped_per_minute(), 2);
  EXPECT_EQ(rates::fps29_97_ndf.dropped_per_minute(), 0);
  EXPECT_EQ(rates::fps59_94_df.nominal(), 60);
  EXPECT_EQ(rates::fps59_94_df.dropped_per_minute(), 4);
  EXPECT_EQ(rates::fps60.dropped_per_minute(), 0);
}

}  // namespace
}  // namespace swh
