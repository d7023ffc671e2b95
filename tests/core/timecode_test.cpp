// SMPTE timecode: known labels, every frame of a day at the drop-frame rates, refusals.
#include "core/timecode.hpp"

#include <gtest/gtest.h>

#include "swh/error.hpp"

namespace swh {
namespace {

struct LabelRow {
  const char* text;
  FrameRate rate;
  std::int64_t frames;
  friend void PrintTo(const LabelRow& row, std::ostream* out) {
    *out << row.text << " at " << row.rate.name();
  }
};

class TimecodeKnownLabels : public ::testing::TestWithParam<LabelRow> {};

TEST_P(TimecodeKnownLabels, ParseCountAndFormat) {
  const LabelRow& row = GetParam();
  Timecode tc = Timecode::parse(row.text, row.rate);
  EXPECT_EQ(tc.frame_count(), row.frames) << row.text << " at " << row.rate.name();
  EXPECT_EQ(Timecode::from_frame_count(row.frames, row.rate).to_string(), row.text);
}

// Drop-frame values follow from SMPTE 12M: labels ;00 and ;01 (;00–;03 at 59.94) are skipped
// at each minute not divisible by ten.
INSTANTIATE_TEST_SUITE_P(Rows, TimecodeKnownLabels,
                         ::testing::Values(LabelRow{"00:00:00;00", rates::fps29_97_df, 0},
                                           LabelRow{"00:00:59;29", rates::fps29_97_df, 1799},
                                           LabelRow{"00:01:00;02", rates::fps29_97_df, 1800},
                                           LabelRow{"00:01:59;29", rates::fps29_97_df, 3597},
                                           LabelRow{"00:02:00;02", rates::fps29_97_df, 3598},
                                           LabelRow{"00:09:59;29", rates::fps29_97_df, 17981},
                                           LabelRow{"00:10:00;00", rates::fps29_97_df, 17982},
                                           LabelRow{"00:10:00;01", rates::fps29_97_df, 17983},
                                           LabelRow{"00:11:00;02", rates::fps29_97_df, 19782},
                                           LabelRow{"01:00:00;00", rates::fps29_97_df, 107892},
                                           LabelRow{"23:59:59;29", rates::fps29_97_df, 2589407},
                                           LabelRow{"00:00:59;59", rates::fps59_94_df, 3599},
                                           LabelRow{"00:01:00;04", rates::fps59_94_df, 3600},
                                           LabelRow{"00:10:00;00", rates::fps59_94_df, 35964},
                                           LabelRow{"01:00:00;00", rates::fps59_94_df, 215784},
                                           LabelRow{"23:59:59;59", rates::fps59_94_df, 5178815},
                                           LabelRow{"01:00:00:00", rates::fps29_97_ndf, 108000},
                                           LabelRow{"01:00:00:00", rates::fps59_94_ndf, 216000},
                                           LabelRow{"01:00:00:00", rates::fps23_976, 86400},
                                           LabelRow{"01:00:00:00", rates::fps24, 86400},
                                           LabelRow{"22:40:10:00", rates::fps25, 2040250},
                                           LabelRow{"00:00:01:00", rates::fps30, 30},
                                           LabelRow{"00:00:01:00", rates::fps50, 50},
                                           LabelRow{"23:59:59:59", rates::fps60, 5183999}));

TEST(Timecode, FramesPerDay) {
  EXPECT_EQ(frames_per_day(rates::fps29_97_df), 2589408);
  EXPECT_EQ(frames_per_day(rates::fps59_94_df), 5178816);
  EXPECT_EQ(frames_per_day(rates::fps29_97_ndf), 2592000);
  EXPECT_EQ(frames_per_day(rates::fps25), 2160000);
  EXPECT_EQ(frames_per_day(rates::fps23_976), 2073600);
}

// The label after `tc`, counted the way a timecode generator does: one more frame, carries,
// and the drop-frame skip. An oracle independent of the frame-count formulas.
Timecode next_label(Timecode tc) {
  if (++tc.frames == tc.rate.nominal()) {
    tc.frames = 0;
    if (++tc.seconds == 60) {
      tc.seconds = 0;
      if (++tc.minutes == 60) {
        tc.minutes = 0;
        if (++tc.hours == 24) tc.hours = 0;
      }
      if (tc.minutes % 10 != 0) tc.frames = tc.rate.dropped_per_minute();
    }
  }
  return tc;
}

void check_every_frame_of_a_day(const FrameRate& rate) {
  std::int64_t day = frames_per_day(rate);
  Timecode expected = Timecode::parse(rate.drop_frame ? "00:00:00;00" : "00:00:00:00", rate);
  for (std::int64_t n = 0; n < day; ++n) {
    Timecode tc = Timecode::from_frame_count(n, rate);
    ASSERT_EQ(tc, expected) << "frame " << n << ": " << tc.to_string() << " vs "
                            << expected.to_string();
    ASSERT_EQ(tc.frame_count(), n) << tc.to_string();
    std::string text = tc.to_string();
    ASSERT_EQ(Timecode::parse(text, rate), tc) << text;
    expected = next_label(expected);
  }
  EXPECT_EQ(expected, Timecode::from_frame_count(0, rate)) << "the day wraps at midnight";
}

TEST(TimecodeEveryFrame, Day29_97DropFrame) {
  check_every_frame_of_a_day(rates::fps29_97_df);
}
TEST(TimecodeEveryFrame, Day59_94DropFrame) {
  check_every_frame_of_a_day(rates::fps59_94_df);
}

TEST(TimecodeEveryFrame, NonDropRatesCountThroughADay) {
  for (const FrameRate& rate : {rates::fps23_976, rates::fps24, rates::fps25, rates::fps29_97_ndf,
                                rates::fps30, rates::fps50, rates::fps59_94_ndf, rates::fps60}) {
    Timecode expected = Timecode::from_frame_count(0, rate);
    for (std::int64_t n = 0; n < frames_per_day(rate); ++n) {
      Timecode tc = Timecode::from_frame_count(n, rate);
      ASSERT_EQ(tc, expected) << rate.name() << " frame " << n;
      ASSERT_EQ(tc.frame_count(), n);
      expected = next_label(expected);
    }
  }
}

TEST(Timecode, MidnightWrap) {
  const FrameRate& df = rates::fps29_97_df;
  Timecode last = Timecode::parse("23:59:59;29", df);
  EXPECT_EQ(add_frames(last, 1).to_string(), "00:00:00;00");
  EXPECT_EQ(add_frames(Timecode::parse("00:00:00;00", df), -1), last);
  EXPECT_EQ(add_frames(last, 3 * frames_per_day(df) + 3).to_string(), "00:00:00;02");
  EXPECT_EQ(Timecode::from_frame_count(-1, df), last);
  EXPECT_EQ(frames_forward(Timecode::parse("23:59:50:00", rates::fps25),
                           Timecode::parse("00:00:10:00", rates::fps25)),
            500);
  EXPECT_EQ(frames_forward(last, last), 0);
  EXPECT_THROW(frames_forward(last, Timecode::parse("00:00:00:00", rates::fps30)), Error);
}

struct BadLabel {
  const char* text;
  FrameRate rate;
  const char* says;  // part of the message
  int column;
  friend void PrintTo(const BadLabel& row, std::ostream* out) {
    *out << row.text << " at " << row.rate.name();
  }
};

class TimecodeRefuses : public ::testing::TestWithParam<BadLabel> {};

TEST_P(TimecodeRefuses, WithAClearMessage) {
  const BadLabel& row = GetParam();
  try {
    Timecode tc = Timecode::parse(row.text, row.rate);
    ADD_FAILURE() << "'" << row.text << "' was read as " << tc.to_string();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::parse_error);
    EXPECT_NE(std::string(e.what()).find(row.says), std::string::npos) << e.what();
    ASSERT_TRUE(e.where().column.has_value());
    EXPECT_EQ(*e.where().column, row.column) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Rows, TimecodeRefuses,
    ::testing::Values(BadLabel{"00:01:00;00", rates::fps29_97_df, "skips frames 00–01", 10},
                      BadLabel{"00:01:00;01", rates::fps29_97_df,
                               "the label after 00:00:59;29 is 00:01:00;02", 10},
                      BadLabel{"13:59:00;01", rates::fps29_97_df, "does not exist at 29.97df", 10},
                      BadLabel{"00:01:00;03", rates::fps59_94_df, "skips frames 00–03", 10},
                      BadLabel{"00:00:00:30", rates::fps29_97_df, "frames run 00–29", 10},
                      BadLabel{"00:00:00:25", rates::fps25, "frames run 00–24", 10},
                      BadLabel{"00:00:00:24", rates::fps23_976, "frames run 00–23", 10},
                      BadLabel{"00:00:00;00", rates::fps25, "not a drop-frame rate", 9},
                      BadLabel{"24:00:00:00", rates::fps25, "hours run 00–23", 1},
                      BadLabel{"00:60:00:00", rates::fps25, "minutes run 00–59", 4},
                      BadLabel{"0:00:60:00", rates::fps25, "seconds run 00–59", 6},
                      BadLabel{"garbage", rates::fps25, "start with the hours", 1},
                      BadLabel{"", rates::fps25, "start with the hours", 1},
                      BadLabel{"00-00-00-00", rates::fps25, "expected ':' after the hours", 3},
                      BadLabel{"00:0:00:00", rates::fps25, "two digits of minutes", 4},
                      BadLabel{"00:00:00:0", rates::fps25, "2 digits of frames", 10},
                      BadLabel{"00:00:00:000", rates::fps25, "2 digits of frames", 10},
                      BadLabel{"00:00:00:00 ", rates::fps25, "2 digits of frames", 10},
                      BadLabel{"00:00:00", rates::fps25, "before the frames", 9}));

TEST(Timecode, AcceptsColonsAtDropFrameAndOneDigitHours) {
  EXPECT_EQ(Timecode::parse("01:00:00:00", rates::fps29_97_df).frame_count(), 107892);
  EXPECT_EQ(Timecode::parse("1:00:00;00", rates::fps29_97_df).frame_count(), 107892);
  EXPECT_EQ(Timecode::parse("00:10:00.00", rates::fps29_97_df).frame_count(), 17982);
}

TEST(Timecode, OfChecksTheLabel) {
  EXPECT_EQ(Timecode::of(1, 0, 0, 0, rates::fps29_97_df).frame_count(), 107892);
  EXPECT_THROW(Timecode::of(0, 1, 0, 0, rates::fps29_97_df), Error);
  EXPECT_THROW(Timecode::of(0, 0, 0, -1, rates::fps25), Error);
}

TEST(Timecode, ThreeDigitFramesAboveOneHundredFps) {
  FrameRate fast = FrameRate::parse("120");
  Timecode tc = Timecode::parse("00:00:01:119", fast);
  EXPECT_EQ(tc.frame_count(), 239);
  EXPECT_EQ(tc.to_string(), "00:00:01:119");
}

}  // namespace
}  // namespace swh
