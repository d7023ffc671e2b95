// LTC: libltc's own test recording decoded to its published frames and offsets; encoding and
// decoding at every LTC rate with detection; drop-outs, jumps and reverse play.
#include "formats/ltc.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/media_time.hpp"
#include "swh/error.hpp"

namespace swh {
// Names parameterised tests by the rate rather than by its bytes.
void PrintTo(const FrameRate& rate, std::ostream* out) {
  *out << rate.name();
}
}  // namespace swh

namespace swh::formats {
namespace {

const std::string kLtc = SWH_SHARED_FIXTURES "/ltc/";

struct Expected {
  std::string label;
  std::int64_t first, last;
};

std::vector<Expected> expected_frames() {
  std::ifstream in(kLtc + "timecode.txt");
  std::vector<Expected> rows;
  std::string date, zone, label, bar;
  std::int64_t first, last;
  while (in >> date >> zone >> label >> bar >> first >> last) rows.push_back({label, first, last});
  return rows;
}

TEST(Ltc, LibltcTestRecordingDecodesToItsPublishedFrames) {
  if (!std::filesystem::exists(kLtc + "timecode.raw"))
    GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  std::ifstream in(kLtc + "timecode.raw", std::ios::binary);
  std::vector<std::uint8_t> raw((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  std::vector<Expected> expected = expected_frames();
  ASSERT_EQ(expected.size(), 47u);
  // 882 samples per frame at 25 fps: the recording's rate is 22050 Hz.
  LtcDecoder decoder(22050);
  decoder.write_unsigned8(std::span<const std::uint8_t>(raw).first(10000));
  decoder.write_unsigned8(std::span<const std::uint8_t>(raw).subspan(10000));
  LtcTrack track = decoder.finish();
  EXPECT_TRUE(track.rate_detected);
  EXPECT_EQ(track.rate, rates::fps25);
  ASSERT_EQ(track.frames.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(track.frames[i].timecode.to_string(), expected[i].label) << i;
    EXPECT_EQ(track.frames[i].first_sample, expected[i].first) << i;
    EXPECT_EQ(track.frames[i].last_sample, expected[i].last) << i;
  }
  EXPECT_TRUE(track.events.empty());
  // The same audio as floats decodes to the same frames.
  std::vector<float> as_float(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i)
    as_float[i] = (static_cast<float>(raw[i]) - 128.0f) / 127.0f;
  LtcTrack from_float = decode_ltc(as_float, 22050);
  ASSERT_EQ(from_float.frames.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_LE(std::llabs(from_float.frames[i].first_sample - expected[i].first), 2) << i;
}

class LtcRates : public ::testing::TestWithParam<FrameRate> {};

TEST_P(LtcRates, EncodeDecodeAndDetect) {
  const FrameRate rate = GetParam();
  const int sample_rate = 48000;
  // Start just before a ten-minute boundary so that drop-frame labels are exercised.
  Timecode start = Timecode::from_frame_count(frames_per_day(rate) / 144 * 3 - 40, rate);
  std::vector<float> audio = encode_ltc(start, 240, sample_rate);
  LtcTrack track = decode_ltc(audio, sample_rate);
  EXPECT_EQ(track.rate, rate) << "detected " << track.rate.name();
  ASSERT_GE(track.frames.size(), 238u);
  EXPECT_TRUE(track.events.empty()) << track.events.front().description;
  for (std::size_t i = 0; i < track.frames.size(); ++i) {
    EXPECT_EQ(track.frames[i].timecode, add_frames(start, static_cast<std::int64_t>(i))) << i;
    // Each frame begins where its video frame does, within a few samples.
    EXPECT_NEAR(
        static_cast<double>(track.frames[i].first_sample),
        static_cast<double>(first_sample_of_frame(static_cast<std::int64_t>(i), rate, sample_rate)),
        12.0)
        << i;
  }
  std::optional<double> at_start = track.frame_at_sample(0);
  ASSERT_TRUE(at_start.has_value());
  EXPECT_NEAR(*at_start, static_cast<double>(start.frame_count()), 0.02);
  std::int64_t middle = first_sample_of_frame(100, rate, sample_rate) + 5;
  EXPECT_EQ(track.timecode_at_sample(middle), add_frames(start, 100));
}

INSTANTIATE_TEST_SUITE_P(Rates, LtcRates,
                         ::testing::Values(rates::fps23_976, rates::fps24, rates::fps25,
                                           rates::fps29_97_df, rates::fps29_97_ndf, rates::fps30),
                         [](const ::testing::TestParamInfo<FrameRate>& row) {
                           std::string name = row.param.name();
                           for (char& c : name)
                             c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return name;
                         });

TEST(Ltc, ReportsDropoutsJumpsAndReversePlay) {
  const int sr = 48000;
  Timecode a = Timecode::parse("10:00:00:00", rates::fps25);
  std::vector<float> audio = encode_ltc(a, 100, sr);
  // Silence 0.5 s in the middle: a drop-out, after which the labels continue as elapsed time says.
  std::fill(audio.begin() + 1920 * 40, audio.begin() + 1920 * 40 + sr / 2, 0.0f);
  LtcTrack gap = decode_ltc(audio, sr);
  ASSERT_EQ(gap.events.size(), 1u);
  EXPECT_EQ(gap.events[0].kind, LtcEvent::Kind::dropout);
  EXPECT_NE(gap.events[0].description.find("no LTC from 1.600 s to 2.120 s"), std::string::npos)
      << gap.events[0].description;
  for (const LtcFrame& f : gap.frames)
    EXPECT_LE(f.last_sample - f.first_sample + 1, 1921) << f.timecode.to_string();
  // Two recordings spliced: the labels jump.
  std::vector<float> spliced = encode_ltc(a, 50, sr);
  std::vector<float> later = encode_ltc(Timecode::parse("10:05:00:00", rates::fps25), 50, sr);
  spliced.insert(spliced.end(), later.begin(), later.end());
  LtcTrack jump = decode_ltc(spliced, sr);
  bool jumped = false;
  for (const LtcEvent& e : jump.events)
    jumped |=
        e.kind == LtcEvent::Kind::jump && e.description.find("to 10:05:00:00") != std::string::npos;
  EXPECT_TRUE(jumped);
  // Played backwards: frames are read in reverse and count down.
  std::vector<float> backwards(audio.rbegin(), audio.rend());
  LtcTrack reverse = decode_ltc(encode_ltc(a, 100, sr), sr);
  LtcTrack reversed = decode_ltc(std::vector<float>(backwards), sr);
  ASSERT_FALSE(reversed.frames.empty());
  EXPECT_TRUE(reversed.frames[0].reverse);
  EXPECT_GT(reversed.frames[0].timecode.frame_count(),
            reversed.frames.back().timecode.frame_count());
  EXPECT_FALSE(reverse.frames[0].reverse);
}

TEST(Ltc, AGivenRateIsUsedAndWrongLabelsAreReported) {
  std::vector<float> thirty = encode_ltc(Timecode::parse("01:00:00:20", rates::fps30), 60, 48000);
  LtcTrack as_25 = decode_ltc(thirty, 48000, rates::fps25);
  EXPECT_FALSE(as_25.rate_detected);
  bool bad = false;
  for (const LtcEvent& e : as_25.events) bad |= e.kind == LtcEvent::Kind::bad_label;
  EXPECT_TRUE(bad) << "frame labels 25–29 do not exist at 25 fps";
  EXPECT_TRUE(decode_ltc(std::vector<float>(48000, 0.0f), 48000).empty()) << "silence holds no LTC";
  EXPECT_THROW(encode_ltc(Timecode::parse("00:00:00:00", rates::fps50), 10, 48000), Error);
  EXPECT_THROW(LtcDecoder(0), Error);
}

}  // namespace
}  // namespace swh::formats
