// Frame, sample and second conversions, and exact time ranges.
#include "core/media_time.hpp"

#include <gtest/gtest.h>

#include "core/timecode.hpp"
#include "swh/error.hpp"

namespace swh {
namespace {

TEST(MediaTime, DropFrameHourIsJustUnderAnHourOfClock) {
  std::int64_t frames = Timecode::parse("01:00:00;00", rates::fps29_97_df).frame_count();
  EXPECT_EQ(frame_start_seconds(frames, rates::fps29_97_df), Rational::of(107892 * 1001, 30000));
  EXPECT_EQ(to_decimal_string(frame_start_seconds(frames, rates::fps29_97_df)), "3599.9964");
}

TEST(MediaTime, SamplesOfNtscFrames) {
  // Frame 1 at 29.97 starts 1601.6 samples into 48 kHz audio.
  EXPECT_EQ(first_sample_of_frame(1, rates::fps29_97_ndf, 48000), 1602);
  EXPECT_EQ(frame_containing_sample(1601, rates::fps29_97_ndf, 48000), 0);
  EXPECT_EQ(frame_containing_sample(1602, rates::fps29_97_ndf, 48000), 1);
  // Five frames at 29.97 are exactly 8008 samples.
  EXPECT_EQ(first_sample_of_frame(5, rates::fps29_97_ndf, 48000), 8008);
  EXPECT_EQ(first_sample_of_frame(25, rates::fps25, 48000), 48000);
  EXPECT_EQ(first_sample_of_frame(-1, rates::fps25, 48000), -1920);
}

TEST(MediaTime, FrameOfFirstSampleIsTheFrameAtEveryRate) {
  const FrameRate frame_rates[] = {rates::fps23_976,    rates::fps24, rates::fps25,
                                   rates::fps29_97_df,  rates::fps30, rates::fps50,
                                   rates::fps59_94_ndf, rates::fps60};
  for (const FrameRate& rate : frame_rates) {
    for (std::int64_t sample_rate : {8000, 16000, 22050, 44100, 48000, 96000, 192000}) {
      for (std::int64_t f = -50; f < 20000; f += 7) {
        std::int64_t first = first_sample_of_frame(f, rate, sample_rate);
        ASSERT_EQ(frame_containing_sample(first, rate, sample_rate), f)
            << rate.name() << " at " << sample_rate << " Hz, frame " << f;
        ASSERT_EQ(frame_containing_sample(first - 1, rate, sample_rate), f - 1)
            << rate.name() << " at " << sample_rate << " Hz, frame " << f;
      }
    }
  }
}

TEST(MediaTime, SecondsToFramesAndSamples) {
  EXPECT_EQ(frame_at_seconds(Rational::parse("3599.9964"), rates::fps29_97_df), 107892);
  EXPECT_EQ(frame_at_seconds(Rational::parse("3599.996"), rates::fps29_97_df), 107891);
  EXPECT_EQ(frame_at_seconds(Rational::parse("-0.01"), rates::fps25), -1);
  EXPECT_EQ(sample_at_seconds(Rational::parse("81610"), 48000), 3917280000LL);
  EXPECT_EQ(sample_start_seconds(2190940753LL, 48000), Rational::of(2190940753LL, 48000));
  EXPECT_THROW(sample_at_seconds(Rational::of(1), 0), Error);
}

TEST(TimeRange, IntersectsStreamsAtDifferentRatesExactly) {
  // 10 s of 48 kHz audio from 1 s in, against 300 frames of 29.97 video from frame 60
  // (2.002 s to 12.012 s).
  TimeRange audio = TimeRange::of_samples(48000, 480000, 48000);
  TimeRange video = TimeRange::of_frames(60, 300, rates::fps29_97_ndf);
  ASSERT_TRUE(overlaps(audio, video));
  TimeRange common = intersection(audio, video);
  EXPECT_EQ(common.begin, Rational::parse("2.002"));
  EXPECT_EQ(common.end, Rational::of(11));
  EXPECT_EQ(common.duration(), Rational::parse("8.998"));
  EXPECT_EQ(hull(audio, video), TimeRange::of(Rational::of(1), Rational::parse("12.012")));
  EXPECT_TRUE(common.contains(Rational::of(5)));
  EXPECT_FALSE(common.contains(common.end));
}

TEST(TimeRange, DisjointAndReversed) {
  TimeRange a = TimeRange::of(Rational::of(0), Rational::of(1));
  TimeRange b = TimeRange::of(Rational::of(1), Rational::of(2));
  EXPECT_FALSE(overlaps(a, b)) << "half-open ranges that touch do not overlap";
  EXPECT_TRUE(intersection(a, b).empty());
  EXPECT_THROW(TimeRange::of(Rational::of(2), Rational::of(1)), Error);
}

}  // namespace
}  // namespace swh
