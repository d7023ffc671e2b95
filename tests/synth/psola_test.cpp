// TD-PSOLA on real speech, with Praat's overlap-add (Manipulation: Get resynthesis) as the
// reference: both shift the same recordings, and Praat measures both results — their f0
// against the original's times the factor, their long-term spectra against the original's.
#include "synth/psola.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "formats/audio.hpp"
#include "prosody/epochs.hpp"
#include "support/harmonic_sound.hpp"
#include "support/praat.hpp"
#include "support/real_speech.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"
#include "synth/utterance.hpp"

namespace swh::synth {
namespace {

namespace fs = std::filesystem;

struct Voice {
  std::vector<float> samples;
  int rate = 0;
  std::vector<std::int32_t> epochs;
  double max_period_samples = 0;
  std::vector<float> shifted(double factor) const {
    return shift_pitch(samples, epochs, max_period_samples, factor);
  }
};

Voice voice_of(std::vector<float> samples, int rate) {
  Voice v{std::move(samples), rate, {}, 0};
  const prosody::Epochs e =
      prosody::find_epochs(v.samples, rate, prosody::track_pitch(v.samples, rate));
  for (const std::size_t s : e.samples) v.epochs.push_back(static_cast<std::int32_t>(s));
  v.max_period_samples = e.max_period_s * rate;
  return v;
}

Voice voice_of(const std::string& wav) {
  return voice_of(formats::read_audio_channel(wav, 0), formats::read_audio_info(wav).sample_rate);
}

TEST(Psola, AFactorOfOneGivesTheSoundBack) {
  std::vector<Voice> voices = {voice_of(
      swh::testing::harmonic_sound(1.0, 48000, [](double t) { return 110 + 90 * t; }), 48000)};
  for (const std::string& file : swh::testing::real_speech_recordings())
    voices.push_back(voice_of(file));
  for (const Voice& v : voices) {
    ASSERT_GT(v.epochs.size(), 50u);
    const std::vector<float> same = v.shifted(1.0);
    ASSERT_EQ(same.size(), v.samples.size());
    float worst = 0;
    for (std::size_t i = 0; i < same.size(); ++i)
      worst = std::max(worst, std::abs(same[i] - v.samples[i]));
    EXPECT_LT(worst, 1e-5f) << v.rate << " Hz, " << v.samples.size() << " samples";
  }
}

TEST(Psola, AHarmonicVoiceMovesByTheFactor) {
  const Voice v =
      voice_of(swh::testing::harmonic_sound(1.0, 16000, [](double) { return 150.0; }), 16000);
  for (const double factor : {0.8, 1.25}) {
    const prosody::PitchTrack track = prosody::track_pitch(v.shifted(factor), 16000);
    std::size_t voiced = 0;
    for (const prosody::PitchFrame& f : track.frames) {
      if (f.time_s < 0.1 || f.time_s > 0.9) continue;
      ASSERT_GT(f.f0_hz, 0) << factor << " at " << f.time_s;
      EXPECT_NEAR(f.f0_hz, 150 * factor, 0.01 * 150 * factor) << factor << " at " << f.time_s;
      ++voiced;
    }
    EXPECT_GT(voiced, 70u);
  }
}

TEST(Psola, RefusesWhatItCannotShift) {
  const std::vector<float> x(100, 0.0f);
  EXPECT_THROW(shift_pitch(x, std::vector<std::int32_t>{10, 20}, 30, 0), Error);
  EXPECT_THROW(shift_pitch(x, std::vector<std::int32_t>{10, 20}, 30, std::nan("")), Error);
  EXPECT_THROW(shift_pitch(x, std::vector<std::int32_t>{20, 10}, 30, 1.1), Error);
  EXPECT_THROW(shift_pitch(x, std::vector<std::int32_t>{10, 100}, 30, 1.1), Error);
  EXPECT_TRUE(shift_pitch({}, {}, 30, 1.1).empty());
  // Without epochs there is no voice to move: the sound comes back as it was.
  EXPECT_EQ(shift_pitch(x, {}, 30, 1.1), x);
}

class PsolaAgainstPraat : public swh::testing::TempFolderTest {
 protected:
  // Praat's own PSOLA: a Manipulation whose pitch tier is multiplied by `factor`.
  std::string praat_shifted(const std::string& wav, double factor) {
    const std::string out = path("praat.wav");
    swh::testing::run_praat(path(""), "psola.praat",
                            "form PSOLA\n  sentence in\n  real factor\n  sentence out\nendform\n"
                            "sound = Read from file: in$\n"
                            "manipulation = To Manipulation: 0.01, 75, 600\n"
                            "tier = Extract pitch tier\n"
                            "Multiply frequencies: 0, 1e6, factor\n"
                            "selectObject: manipulation, tier\n"
                            "Replace pitch tier\n"
                            "selectObject: manipulation\n"
                            "Get resynthesis (overlap-add)\n"
                            "Save as WAV file: out$\n",
                            {wav, std::to_string(factor), out});
    return out;
  }
  // Praat's long-term average spectrum in 100 Hz bins, dB.
  std::vector<double> praat_ltas(const std::string& wav) {
    return swh::testing::praat_values(path(""), "ltas",
                                      "form LTAS\n  sentence in\n  sentence out\nendform\n"
                                      "Read from file: in$\n"
                                      "To Ltas: 100\n"
                                      "n = Get number of bins\n"
                                      "writeFileLine: out$, n\n"
                                      "for i to n\n"
                                      "  v = Get value in bin: i\n"
                                      "  appendFileLine: out$, v\n"
                                      "endfor\n",
                                      wav);
  }
};

struct Measured {
  double on_target = 0;    // share of frames voiced in both whose f0 is within 3% of the goal
  double voiced = 0;       // voiced frames kept, of the original's
  double spectrum_db = 0;  // RMS dB difference of the long-term spectrum from the original's
};

TEST_F(PsolaAgainstPraat, ShiftsRealSpeechAsPraatDoes) {
  const std::vector<std::string> files = swh::testing::real_speech_recordings();
  if (files.empty()) GTEST_SKIP() << "../shared and pocketsphinx-testdata are absent: skipped";
  double swh_on_target = 0, praat_on_target = 0;
  int shifts = 0;
  for (const std::string& file : files) {
    const Voice v = voice_of(file);
    const auto original_pitch = swh::testing::praat_pitch(file, path(""));
    const std::vector<double> original_ltas = praat_ltas(file);
    for (const double factor : {0.84, 1.19}) {  // three semitones down and up
      const std::string ours = path("ours.wav");
      const std::vector<float> shifted = v.shifted(factor);
      ASSERT_EQ(shifted.size(), v.samples.size()) << "the duration stays";
      formats::write_broadcast_wav(ours, shifted, formats::BroadcastWavOptions::float32(v.rate));
      const auto measure = [&](const std::string& wav) {
        Measured m;
        const auto pitch = swh::testing::praat_pitch(wav, path(""));
        std::size_t both = 0, close = 0, original_voiced = 0, kept = 0;
        for (std::size_t i = 0; i < original_pitch.size(); ++i) {
          if (original_pitch[i].second <= 0) continue;
          ++original_voiced;
          // The frame of the result nearest in time (Praat's output may be a sample shorter).
          const auto at = std::lower_bound(
              pitch.begin(), pitch.end(), original_pitch[i].first - 1e-4,
              [](const std::pair<double, double>& f, double t) { return f.first < t; });
          if (at == pitch.end() || at->second <= 0) continue;
          ++kept;
          ++both;
          close += std::abs(at->second / original_pitch[i].second - factor) <= 0.03 * factor;
        }
        m.on_target =
            static_cast<double>(close) / static_cast<double>(std::max<std::size_t>(both, 1));
        m.voiced = static_cast<double>(kept) / static_cast<double>(original_voiced);
        const std::vector<double> ltas = praat_ltas(wav);
        double sum = 0;
        std::size_t bins = 0;
        for (std::size_t b = 1; b < std::min<std::size_t>({50, ltas.size(), original_ltas.size()});
             ++b) {
          sum += (ltas[b] - original_ltas[b]) * (ltas[b] - original_ltas[b]);
          ++bins;
        }
        m.spectrum_db = std::sqrt(sum / static_cast<double>(bins));
        return m;
      };
      const Measured swh = measure(ours);
      const Measured praat = measure(praat_shifted(file, factor));
      std::printf(
          "%s x%.2f: f0 on target swh %.1f%% Praat %.1f%%; voiced kept swh %.1f%% Praat "
          "%.1f%%; spectrum 0-5 kHz off by swh %.2f dB Praat %.2f dB\n",
          fs::path(file).filename().c_str(), factor, 100 * swh.on_target, 100 * praat.on_target,
          100 * swh.voiced, 100 * praat.voiced, swh.spectrum_db, praat.spectrum_db);
      EXPECT_GE(swh.on_target, 0.88) << file << " x" << factor;
      swh_on_target += swh.on_target;
      praat_on_target += praat.on_target;
      ++shifts;
      EXPECT_GE(swh.voiced, praat.voiced - 0.05) << file << " x" << factor;
      EXPECT_LE(swh.spectrum_db, praat.spectrum_db + 1.5) << file << " x" << factor;
    }
  }
  std::printf("f0 on target over %d shifts: swh %.1f%%, Praat %.1f%%\n", shifts,
              100 * swh_on_target / shifts, 100 * praat_on_target / shifts);
  EXPECT_GE(swh_on_target, praat_on_target - 0.03 * shifts);
}

}  // namespace
}  // namespace swh::synth
