// GCC-PHAT lag between two recordings: exact shifts, sub-sample shifts, and a simulated
// camcorder's own audio against the audio recorder, to well under a millisecond.
#include "ingest/audio_lag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "core/file.hpp"
#include "formats/audio.hpp"
#include "formats/video.hpp"
#include "simulate/session.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

#include <nlohmann/json.hpp>

namespace swh::ingest {
namespace {

std::vector<float> noise(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> d(0.0f, 0.3f);
  std::vector<float> v(n);
  for (float& x : v) x = d(rng);
  return v;
}

TEST(AudioLag, WholeSampleShiftsEitherWay) {
  std::vector<float> reference = noise(3 * 48000, 1);
  std::vector<float> late(reference.begin() + 12000, reference.end());  // starts 0.25 s in
  AudioLag a = estimate_audio_lag(reference, late, 48000, 1.0);
  EXPECT_NEAR(a.lag_s, 0.25, 1e-6);
  EXPECT_GT(a.confidence, 3.0);
  std::vector<float> early(5000, 0.0f);
  early.insert(early.end(), reference.begin(), reference.end());  // starts before the reference
  AudioLag b = estimate_audio_lag(reference, early, 48000, 1.0);
  EXPECT_NEAR(b.lag_s, -5000.0 / 48000, 1e-6);
}

TEST(AudioLag, SubSampleShift) {
  // Two hundred tones across the band (broadband, as speech is), the second copy 10.4 samples
  // further on, computed exactly rather than interpolated.
  std::mt19937_64 rng(5);
  std::vector<std::pair<double, double>> partials;
  for (int k = 0; k < 200; ++k)
    partials.push_back({100 + static_cast<double>(rng() % 790000) / 100.0,
                        static_cast<double>(rng() % 6283) / 1000.0});
  auto tones = [&](double t) {
    double v = 0;
    for (auto [f, phase] : partials) v += std::sin(2 * std::numbers::pi * f * t + phase);
    return v / 20;
  };
  const int rate = 48000;
  std::vector<float> a(rate), b(rate);
  for (int i = 0; i < rate; ++i) {
    a[static_cast<std::size_t>(i)] = static_cast<float>(tones(static_cast<double>(i) / rate));
    b[static_cast<std::size_t>(i)] =
        static_cast<float>(tones((static_cast<double>(i) + 10.4) / rate));
  }
  AudioLag lag = estimate_audio_lag(a, b, rate, 0.01);
  EXPECT_NEAR(lag.lag_s * rate, 10.4, 0.25);
}

class AudioLagOnASimulatedTake : public swh::testing::TempFolderTest {};

TEST_F(AudioLagOnASimulatedTake, CameraAgainstRecorderWithinAMillisecond) {
  simulate::SimulateOptions o;
  o.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  o.out = path("session");
  if (!std::filesystem::exists(o.skeleton)) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  simulate::SimulatedSession session = simulate::simulate_session(o);
  for (const simulate::SimulatedTake& take : session.takes) {
    nlohmann::json truth =
        nlohmann::json::parse(read_file(o.out + "/" + take.folder + "/truth.json"));
    std::vector<float> recorder = formats::read_audio_channel(o.out + "/" + take.audio, 0);
    formats::VideoAudio camera = formats::read_video_audio(o.out + "/" + take.video);
    AudioLag lag = estimate_audio_lag(recorder, camera.mono, camera.sample_rate, 1.0);
    EXPECT_NEAR(lag.lag_s, truth["streams"]["video"]["offset_s"].get<double>(), 0.001)
        << take.folder;
    EXPECT_GT(lag.confidence, 3.0) << take.folder;
  }
}

TEST(AudioLag, RefusesEmptySignals) {
  std::vector<float> some(10, 0.1f);
  EXPECT_THROW(estimate_audio_lag({}, some, 48000, 1), Error);
  EXPECT_THROW(estimate_audio_lag(some, some, 0, 1), Error);
}

}  // namespace
}  // namespace swh::ingest
