// Reading an instant in one unit and restating it in the others.
#include "core/time_conversion.hpp"

#include <gtest/gtest.h>

#include "swh/error.hpp"

namespace swh {
namespace {

TEST(TimeConversion, GuessesTheUnit) {
  EXPECT_EQ(guess_time_unit("01:00:00;00"), TimeUnit::timecode);
  EXPECT_EQ(guess_time_unit("01:00:00:00"), TimeUnit::timecode);
  EXPECT_EQ(guess_time_unit("12.5"), TimeUnit::seconds);
  EXPECT_EQ(guess_time_unit("12s"), TimeUnit::seconds);
  EXPECT_EQ(guess_time_unit("107892"), TimeUnit::frames);
  EXPECT_EQ(parse_time_unit("samples"), TimeUnit::samples);
  EXPECT_THROW(parse_time_unit("minutes"), Error);
}

TEST(TimeConversion, TimecodeToEveryUnit) {
  TimeInUnits t = convert_time("01:00:00;00", TimeUnit::timecode, rates::fps29_97_df, 48000);
  EXPECT_EQ(t.frames, 107892);
  EXPECT_EQ(t.day, 0);
  EXPECT_EQ(t.seconds, Rational::of(107892 * 1001, 30000));
  EXPECT_EQ(t.samples, 172799828);  // ceil(3599.9964 × 48000 = 172799827.2)
}

TEST(TimeConversion, FieldRecorderTimeReference) {
  // The Zoom F8 fixture's bext TimeReference: 3917280000 samples at 48 kHz is 22:40:10:00.
  TimeInUnits t = convert_time("3917280000", TimeUnit::samples, rates::fps25, 48000);
  EXPECT_EQ(t.timecode.to_string(), "22:40:10:00");
  EXPECT_EQ(t.seconds, Rational::of(81610));
}

TEST(TimeConversion, FramesBeyondADayKeepTheirDay) {
  TimeInUnits next = convert_time("2589410", TimeUnit::frames, rates::fps29_97_df, 48000);
  EXPECT_EQ(next.day, 1);
  EXPECT_EQ(next.timecode.to_string(), "00:00:00;02");
  TimeInUnits before = convert_time("-1", TimeUnit::frames, rates::fps29_97_df, 48000);
  EXPECT_EQ(before.day, -1);
  EXPECT_EQ(before.timecode.to_string(), "23:59:59;29");
}

TEST(TimeConversion, SecondsLandInTheirFrame) {
  TimeInUnits t = convert_time("12.5s", TimeUnit::seconds, rates::fps23_976, 48000);
  EXPECT_EQ(t.seconds, Rational::of(25, 2));
  EXPECT_EQ(t.frames, 299);  // 12.5 × 24000/1001 = 299.7
  EXPECT_EQ(t.samples, 600000);
}

TEST(TimeConversion, RefusesWhatIsNotInTheUnit) {
  EXPECT_THROW(convert_time("12.5", TimeUnit::frames, rates::fps25, 48000), Error);
  EXPECT_THROW(convert_time("abc", TimeUnit::seconds, rates::fps25, 48000), Error);
  EXPECT_THROW(convert_time("1.5", TimeUnit::samples, rates::fps25, 48000), Error);
  EXPECT_THROW(convert_time("00:01:00;00", TimeUnit::timecode, rates::fps29_97_df, 48000), Error);
}

}  // namespace
}  // namespace swh
