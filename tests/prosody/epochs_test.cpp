// Epochs against what is known: harmonic voices of known f0, and Praat's To PointProcess (cc)
// run headless on real speech.
#include "prosody/epochs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "formats/audio.hpp"
#include "support/harmonic_sound.hpp"
#include "support/praat.hpp"
#include "support/real_speech.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::prosody {
namespace {

namespace fs = std::filesystem;
using swh::testing::harmonic_sound;

const std::string kShared = SWH_SHARED_FIXTURES;

Epochs epochs_of(const std::vector<float>& sound, int rate) {
  return find_epochs(sound, rate, track_pitch(sound, rate));
}

TEST(Epochs, OnePerPeriodOfASteadyVoiceAtOnePhase) {
  std::vector<float> sound(24000, 0.0f);  // half a second of silence first
  const std::vector<float> vowel = harmonic_sound(1.0, 48000, [](double) { return 200.0; });
  sound.insert(sound.end(), vowel.begin(), vowel.end());
  const Epochs e = epochs_of(sound, 48000);
  ASSERT_GT(e.samples.size(), 180u);
  EXPECT_LE(e.samples.size(), 201u);
  EXPECT_GE(e.samples.front(), 24000u - 480) << "none in the silence";
  EXPECT_NEAR(e.max_period_s, 1.25 / 75, 1e-9);
  // Every mark at the cycle's largest extremum, all of one sign (but where the vowel starts
  // out of silence, the first cycle's mark may sit on its onset).
  float peak = 0;
  for (const float v : vowel) peak = std::max(peak, std::abs(v));
  const float sign = sound[e.samples[e.samples.size() / 2]] < 0 ? -1.0f : 1.0f;
  for (std::size_t i = 0; i < e.samples.size(); ++i) {
    if (e.samples[i] > 24000 + 240) {
      ASSERT_GT(sign * sound[e.samples[i]], 0.95f * peak) << "epoch " << i << " left the peak";
    }
    if (i > 0) {
      EXPECT_NEAR(static_cast<double>(e.samples[i] - e.samples[i - 1]), 240.0, 2.0) << i;
    }
  }
}

TEST(Epochs, FollowAGlidingVoice) {
  const auto f0 = [](double t) { return 120.0 + 120.0 * t / 1.5; };
  const std::vector<float> sound = harmonic_sound(1.5, 16000, f0);
  const Epochs e = epochs_of(sound, 16000);
  ASSERT_GT(e.samples.size(), 200u);
  for (std::size_t i = 1; i < e.samples.size(); ++i) {
    const double period = static_cast<double>(e.samples[i] - e.samples[i - 1]);
    const double middle = static_cast<double>(e.samples[i] + e.samples[i - 1]) / 2 / 16000;
    EXPECT_NEAR(period, 16000 / f0(middle), 0.03 * 16000 / f0(middle)) << "at " << middle << " s";
  }
}

TEST(Epochs, BadOptionsAreRefused) {
  const std::vector<float> sound = harmonic_sound(0.5, 16000, [](double) { return 150.0; });
  const PitchTrack pitch = track_pitch(sound, 16000);
  EpochOptions o;
  o.search = 0.6;
  EXPECT_THROW(find_epochs(sound, 16000, pitch, 0, o), Error);
  EXPECT_THROW(find_epochs(sound, 0, pitch), Error);
}

class EpochsAgainstPraat : public swh::testing::TempFolderTest {
 protected:
  // Praat's To PointProcess (cc) from its To Pitch (ac), in seconds.
  std::vector<double> praat_points(const std::string& wav) {
    return swh::testing::praat_values(path(""), "points",
                                      "form Points\n  sentence in\n  sentence out\nendform\n"
                                      "sound = Read from file: in$\n"
                                      "pitch = To Pitch (ac): 0, 75, 15, \"no\", 0.03, 0.45, 0.01, "
                                      "0.35, 0.14, 600\n"
                                      "selectObject: sound, pitch\n"
                                      "To PointProcess (cc)\n"
                                      "n = Get number of points\n"
                                      "writeFileLine: out$, n\n"
                                      "for i to n\n"
                                      "  t = Get time from index: i\n"
                                      "  appendFileLine: out$, fixed$(t, 6)\n"
                                      "endfor\n",
                                      wav);
  }
};

TEST_F(EpochsAgainstPraat, RealSpeechHasPraatsPeriods) {
  const std::vector<std::string> files = swh::testing::real_speech_recordings();
  if (files.empty()) GTEST_SKIP() << "../shared and pocketsphinx-testdata are absent: skipped";
  std::size_t compared = 0, close = 0;
  double ours_voiced = 0, praat_voiced = 0;
  for (const std::string& file : files) {
    const int rate = formats::read_audio_info(file).sample_rate;
    const Epochs ours = epochs_of(formats::read_audio_channel(file, 0), rate);
    const std::vector<double> praat = praat_points(file);
    ASSERT_GT(praat.size(), 50u) << file;
    constexpr double kPraatMaxPeriod = 0.02;  // Praat's default for periods
    for (std::size_t i = 1; i < praat.size(); ++i)
      if (praat[i] - praat[i - 1] <= kPraatMaxPeriod) praat_voiced += praat[i] - praat[i - 1];
    for (std::size_t i = 1; i < ours.samples.size(); ++i) {
      const double a = static_cast<double>(ours.samples[i - 1]) / rate;
      const double b = static_cast<double>(ours.samples[i]) / rate;
      if (b - a > ours.max_period_s) continue;
      ours_voiced += b - a;
      const auto later = std::upper_bound(praat.begin(), praat.end(), (a + b) / 2);
      if (later == praat.begin() || later == praat.end()) continue;
      const double period = *later - *(later - 1);
      if (period > kPraatMaxPeriod) continue;
      ++compared;
      close += std::abs((b - a) - period) <= 0.1 * period;
    }
  }
  const double agree =
      static_cast<double>(close) / static_cast<double>(std::max<std::size_t>(1, compared));
  std::printf(
      "against Praat's PointProcess: %zu periods of %zu files, %.1f%% within 10%%; "
      "voiced %.2f s (Praat %.2f s)\n",
      compared, files.size(), 100 * agree, ours_voiced, praat_voiced);
  EXPECT_GE(agree, 0.9);
  EXPECT_NEAR(ours_voiced, praat_voiced, 0.15 * praat_voiced);
}

TEST_F(EpochsAgainstPraat, AClipHasTheRecordingsEpochs) {
  if (!fs::exists(kShared)) GTEST_SKIP() << "../shared is absent: skipped";
  const std::string file = kShared + "/pitch/mic_F01_sa1.wav";
  const std::vector<float> sound = formats::read_audio_channel(file, 0);
  const PitchTrack pitch = track_pitch(sound, 48000);
  const Epochs whole = find_epochs(sound, 48000, pitch);
  // A clip from 2.5 s to 5.5 s, found with the whole recording's track.
  const std::size_t first = 120000, count = 144000;
  const Epochs clip = find_epochs(std::span<const float>(sound).subspan(first, count), 48000, pitch,
                                  static_cast<double>(first) / 48000);
  ASSERT_GT(clip.samples.size(), 100u);
  std::size_t same = 0;
  for (const std::size_t e : clip.samples) {
    const auto at = std::lower_bound(whole.samples.begin(), whole.samples.end(), e + first);
    same += at != whole.samples.end() && *at == e + first;
  }
  EXPECT_GE(static_cast<double>(same), 0.9 * static_cast<double>(clip.samples.size()));
}

}  // namespace
}  // namespace swh::prosody
