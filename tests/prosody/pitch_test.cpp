// Pitch against what is known: synthetic harmonic sounds of known f0, Praat's To Pitch (ac)
// run headless on real speech (the reference the issue names), and the laryngograph f0 of a
// PTDB-TUG sentence.
#include "prosody/pitch.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "formats/audio.hpp"
#include "support/harmonic_sound.hpp"
#include "support/praat.hpp"
#include "support/real_speech.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::prosody {
namespace {

namespace fs = std::filesystem;

const std::string kShared = SWH_SHARED_FIXTURES;

using swh::testing::harmonic_sound;

TEST(Pitch, SteadyHarmonicSound) {
  std::vector<float> sound(8000, 0.0f);  // half a second of silence first
  const std::vector<float> vowel = harmonic_sound(1.0, 16000, [](double) { return 200.0; });
  sound.insert(sound.end(), vowel.begin(), vowel.end());
  const PitchTrack track = track_pitch(sound, 16000);
  ASSERT_FALSE(track.frames.empty());
  EXPECT_DOUBLE_EQ(track.time_step_s, 0.01);
  int voiced = 0;
  for (const PitchFrame& f : track.frames) {
    if (f.time_s < 0.45) {
      EXPECT_EQ(f.f0_hz, 0) << "silence at " << f.time_s << " s";
    } else if (f.time_s > 0.55) {
      ASSERT_GT(f.f0_hz, 0) << f.time_s;
      EXPECT_NEAR(f.f0_hz, 200, 1) << f.time_s;
      EXPECT_GT(f.strength, 0.9);
      ++voiced;
    }
  }
  EXPECT_GT(voiced, 90);
}

TEST(Pitch, GlideIsFollowedWithoutOctaveJumps) {
  // 120 → 360 Hz in a second: an octave and a half.
  auto f0 = [](double t) { return 120 * std::pow(3.0, t); };
  const PitchTrack track = track_pitch(harmonic_sound(1.0, 48000, f0), 48000);
  int checked = 0;
  for (const PitchFrame& f : track.frames) {
    const double want = f0(f.time_s);
    ASSERT_GT(f.f0_hz, 0) << f.time_s;
    EXPECT_NEAR(f.f0_hz / want, 1.0, 0.02) << f.time_s << " s: " << f.f0_hz << " for " << want;
    ++checked;
  }
  EXPECT_GT(checked, 90);
}

TEST(Pitch, RefusesWhatPraatRefuses) {
  const std::vector<float> short_sound(400, 0.1f);  // 25 ms: under one 40 ms window
  EXPECT_THROW(track_pitch(short_sound, 16000), Error);
  const std::vector<float> sound(16000, 0.1f);
  PitchOptions upside_down;
  upside_down.floor_hz = 500;
  upside_down.ceiling_hz = 100;
  try {
    track_pitch(sound, 16000, upside_down);
    ADD_FAILURE() << "a floor above the ceiling was taken";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::invalid_argument);
    EXPECT_NE(std::string(e.what()).find("floor"), std::string::npos) << e.what();
  }
  EXPECT_THROW(track_pitch(sound, 0), Error);
}

using swh::testing::praat_pitch;

class PitchAgainstPraat : public swh::testing::TempFolderTest {};

double share(std::size_t part, std::size_t whole) {
  return static_cast<double>(part) / static_cast<double>(std::max<std::size_t>(whole, 1));
}

TEST_F(PitchAgainstPraat, RealSpeech) {
  const std::vector<std::string> files = swh::testing::real_speech_recordings();
  if (files.empty()) GTEST_SKIP() << "../shared and pocketsphinx-testdata are absent: skipped";
  std::size_t frames = 0, agree = 0, both = 0, close = 0;
  for (const std::string& file : files) {
    const auto praat = praat_pitch(file, path(""));
    const PitchTrack ours = track_pitch(formats::read_audio_channel(file, 0),
                                        formats::read_audio_info(file).sample_rate);
    ASSERT_EQ(ours.frames.size(), praat.size()) << file;
    for (std::size_t i = 0; i < praat.size(); ++i) {
      ASSERT_NEAR(ours.frames[i].time_s, praat[i].first, 1e-5) << file;
      const double f = ours.frames[i].f0_hz, p = praat[i].second;
      ++frames;
      agree += (f > 0) == (p > 0);
      if (f > 0 && p > 0) {
        ++both;
        close += std::abs(f - p) <= 0.02 * p;
      }
    }
  }
  std::printf(
      "against Praat: %zu frames of %zu files, voicing agrees on %.1f%%, f0 within 2%% on "
      "%.1f%% of %zu both call voiced\n",
      frames, files.size(), 100 * share(agree, frames), 100 * share(close, both), both);
  EXPECT_GE(share(agree, frames), 0.95);
  EXPECT_GE(share(close, both), 0.98);
}

// Voiced frames (by the reference) whose f0 is more than 20% off the laryngograph's, of those
// the track calls voiced: the gross pitch error.
double gross_pitch_error(const std::vector<std::pair<double, double>>& track,
                         const std::vector<double>& reference) {
  std::size_t compared = 0, gross = 0;
  for (const auto& [t, f] : track) {
    const auto i = static_cast<std::size_t>(std::lround(t / 0.01));
    if (i >= reference.size() || reference[i] <= 0 || f <= 0) continue;
    ++compared;
    gross += std::abs(f - reference[i]) > 0.2 * reference[i];
  }
  EXPECT_GT(compared, 100u);
  return share(gross, compared);
}

TEST_F(PitchAgainstPraat, GrossErrorsAgainstTheLaryngographNoWorseThanPraats) {
  if (!fs::exists(kShared)) GTEST_SKIP() << "../shared is absent: skipped";
  const std::string wav = kShared + "/pitch/mic_F01_sa1.wav";
  std::vector<double> reference;  // one row per 10 ms: f0 (0 unvoiced), voicing, energy, ...
  std::ifstream in(kShared + "/pitch/ref_F01_sa1.f0");
  for (std::string line; std::getline(in, line);) {
    std::istringstream row(line);
    double f0 = 0, voiced = 0;
    if (row >> f0 >> voiced) reference.push_back(voiced > 0 ? f0 : 0);
  }
  ASSERT_GT(reference.size(), 700u);
  const PitchTrack ours =
      track_pitch(formats::read_audio_channel(wav, 0), formats::read_audio_info(wav).sample_rate);
  std::vector<std::pair<double, double>> track;
  for (const PitchFrame& f : ours.frames) track.push_back({f.time_s, f.f0_hz});
  const double ours_gpe = gross_pitch_error(track, reference);
  const double praat_gpe = gross_pitch_error(praat_pitch(wav, path("")), reference);
  std::printf("gross pitch error against the laryngograph: swh %.2f%%, Praat %.2f%%\n",
              100 * ours_gpe, 100 * praat_gpe);
  EXPECT_LE(ours_gpe, praat_gpe);
  EXPECT_LT(ours_gpe, 0.05);
}

}  // namespace
}  // namespace swh::prosody
