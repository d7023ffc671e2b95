// Intensity against a sine of known level and against Praat's To Intensity run headless.
#include "prosody/intensity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "formats/audio.hpp"
#include "support/run_program.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::prosody {
namespace {

namespace fs = std::filesystem;

TEST(Intensity, SineOfKnownLevel) {
  // Amplitude 0.1 Pa: mean square 0.005, 10·log10(0.005 / 4e-10) = 70.97 dB.
  std::vector<float> sine(16000);
  for (std::size_t i = 0; i < sine.size(); ++i)
    sine[i] = static_cast<float>(
        0.1 * std::sin(2 * std::numbers::pi * 440 * static_cast<double>(i) / 16000.0));
  const IntensityTrack track = track_intensity(sine, 16000);
  EXPECT_DOUBLE_EQ(track.time_step_s, 0.008);
  ASSERT_GT(track.frames.size(), 100u);
  for (const IntensityFrame& f : track.frames) EXPECT_NEAR(f.db, 70.97, 0.01) << f.time_s;
  const std::vector<float> silence(16000, 0.0f);
  EXPECT_EQ(track_intensity(silence, 16000).frames.front().db, -300);
  EXPECT_THROW(track_intensity(std::vector<float>(100, 0.1f), 16000), Error);
  IntensityOptions none;
  none.minimum_pitch_hz = 0;
  EXPECT_THROW(track_intensity(sine, 16000, none), Error);
}

class IntensityAgainstPraat : public swh::testing::TempFolderTest {};

TEST_F(IntensityAgainstPraat, RealSpeech) {
  const std::string shared = SWH_SHARED_FIXTURES;
  if (!fs::exists(shared)) GTEST_SKIP() << "../shared is absent: skipped";
  const std::string script = write("intensity.praat",
                                   "form I\n  sentence in\n  sentence out\nendform\n"
                                   "Read from file: in$\n"
                                   "To Intensity: 100, 0, \"yes\"\n"
                                   "n = Get number of frames\n"
                                   "writeFileLine: out$, n\n"
                                   "for k to n\n"
                                   "  t = Get time from frame number: k\n"
                                   "  v = Get value in frame: k\n"
                                   "  appendFileLine: out$, fixed$(t, 6), \" \", fixed$(v, 6)\n"
                                   "endfor\n");
  for (const std::string& wav :
       {shared + "/speech/timit-fvmh0/sa1.wav", shared + "/pitch/mic_F01_sa1.wav"}) {
    const std::string out = path("intensity.txt");
    const testing::ProgramResult run =
        testing::run_program({"/usr/bin/praat", "--run", script, wav, out});
    ASSERT_EQ(run.exit_code, 0) << "praat (scripts/bootstrap installs it): " << run.err;
    std::ifstream in(out);
    std::size_t n = 0;
    in >> n;
    const IntensityTrack ours = track_intensity(formats::read_audio_channel(wav, 0),
                                                formats::read_audio_info(wav).sample_rate);
    ASSERT_EQ(ours.frames.size(), n) << wav;
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double t = 0, db = 0;
      in >> t >> db;
      ASSERT_NEAR(ours.frames[i].time_s, t, 1e-6) << wav;
      worst = std::max(worst, std::abs(ours.frames[i].db - db));
    }
    EXPECT_LT(worst, 0.1) << wav << ": dB apart from Praat at worst";  // 0.03–0.06 measured
  }
}

}  // namespace
}  // namespace swh::prosody
