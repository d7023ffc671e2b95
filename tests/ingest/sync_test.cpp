// Stream sync against the simulator's truth: every stream of every take placed by its recorded
// timecode and refined by sound; drift recovered on a long take; disagreements flagged; files
// of different takes refused.
#include "ingest/sync.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include <nlohmann/json.hpp>

#include "core/file.hpp"
#include "support/simulated_session.hpp"
#include "swh/error.hpp"

namespace swh::ingest {
namespace {

namespace fs = std::filesystem;

SyncSettings at(const FrameRate& rate) {
  SyncSettings settings;
  settings.session_rate = rate;
  return settings;
}

struct TakeFiles {
  std::vector<formats::TakeStream> streams;
  nlohmann::json truth;
};

TakeFiles read_take(const fs::path& folder, const formats::TakeStreamContext& context) {
  TakeFiles take;
  take.truth = nlohmann::json::parse(read_file((folder / "truth.json").string()));
  for (const char* kind : {"audio", "video", "markers", "motion"}) {
    std::string name = take.truth["streams"][kind]["file"];
    take.streams.push_back(formats::read_take_stream((folder / name).string(), name, context));
  }
  return take;
}

std::vector<fs::path> take_folders(const std::string& session) {
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(session))
    if (entry.is_directory()) folders.push_back(entry.path());
  std::sort(folders.begin(), folders.end());
  return folders;
}

void expect_truth(const std::string& rate_name) {
  const std::string& session = swh::testing::simulated_session(rate_name);
  FrameRate rate = FrameRate::parse(rate_name);
  formats::TakeStreamContext context{rate, Timecode::parse("00:00:00:00", rate)};
  const char* kinds[] = {"audio", "video", "markers", "motion"};
  std::vector<fs::path> folders = take_folders(session);
  ASSERT_FALSE(folders.empty());
  for (const fs::path& folder : folders) {
    TakeFiles take = read_take(folder, context);
    TakeSync sync = sync_take(take.streams, at(rate));
    EXPECT_EQ(sync.reference, 0u) << "the audio recorder is the reference";
    EXPECT_FALSE(sync.flagged()) << folder;
    for (std::size_t i = 0; i < 4; ++i) {
      const double truth = take.truth["streams"][kinds[i]]["offset_s"];
      const StreamPlacement& p = sync.streams[i];
      // Audio and the camera (refined by its sound) to a millisecond; the optical system and
      // the skeleton to half of one of their 120 Hz frames.
      const double tolerance = i < 2 ? 0.001 : 0.5 / 120;
      EXPECT_NEAR(p.offset_s, truth, tolerance)
          << folder.filename() << " " << kinds[i] << ": " << p.method;
      EXPECT_GE(p.confidence, 0.8) << folder.filename() << " " << kinds[i];
      ASSERT_TRUE(p.time_of_day_s);
    }
    // The recorder's bext TimeReference and its LTC channel agree.
    EXPECT_EQ(take.streams[0].starts.size(), 2u);
    EXPECT_EQ(take.streams[0].ltc_channel, 1);
    EXPECT_DOUBLE_EQ(sync.streams[0].confidence, 1.0) << sync.streams[0].note;
    const double start = take.truth["timecode"]["samples_since_midnight"].get<double>() / 48000;
    EXPECT_NEAR(*sync.streams[0].time_of_day_s, start, 1e-9);
  }
}

TEST(Sync, SimulatedSessionAt25MatchesTruth) {
  if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  expect_truth("25");
}

TEST(Sync, SimulatedSessionAt2997DropFrameMatchesTruth) {
  if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  expect_truth("29.97df");
}

// Band-limited noise under a syllable-like envelope that can be evaluated at any instant
// (windowed-sinc interpolation of a noise sequence), so that a drifting clock is simulated by
// sampling it at the drifting clock's instants.
struct Babble {
  std::vector<float> noise;
  int rate;
  Babble(double seconds, int sample_rate, std::uint64_t seed) : rate(sample_rate) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<float> d(0.0f, 0.3f);
    noise.resize(static_cast<std::size_t>((seconds + 2) * rate));
    for (float& x : noise) x = d(rng);
  }
  float operator()(double t) const {
    constexpr int kTaps = 16;
    constexpr double kCutoff = 0.9;  // of Nyquist
    const double x = t * rate;
    const auto centre = static_cast<std::ptrdiff_t>(std::floor(x));
    double v = 0;
    for (std::ptrdiff_t k = centre - kTaps; k <= centre + kTaps; ++k) {
      if (k < 0 || k >= static_cast<std::ptrdiff_t>(noise.size())) continue;
      const double u = x - static_cast<double>(k);
      const double sinc =
          u == 0 ? 1 : std::sin(std::numbers::pi * kCutoff * u) / (std::numbers::pi * kCutoff * u);
      const double window = 0.5 + 0.5 * std::cos(std::numbers::pi * u / (kTaps + 1));
      v += noise[static_cast<std::size_t>(k)] * kCutoff * sinc * window;
    }
    return static_cast<float>(v * (0.55 + 0.45 * std::sin(2 * std::numbers::pi * 3.3 * t)));
  }
};

formats::TakeStream sound_stream(StreamKind kind, const std::string& name, const Babble& babble,
                                 double seconds, double offset_s, double drift,
                                 double time_of_day_s) {
  formats::TakeStream s;
  s.kind = kind;
  s.file_name = s.path = name;
  s.rate_hz = babble.rate;
  s.sound_rate = babble.rate;
  s.channels = 1;
  s.frames = static_cast<std::int64_t>(seconds * babble.rate);
  s.duration_s = seconds;
  for (std::int64_t i = 0; i < s.frames; ++i)
    s.sound.push_back(babble(offset_s + static_cast<double>(i) / babble.rate * (1 + drift)));
  s.starts.push_back({time_of_day_s, "tc",
                      kind == StreamKind::audio ? "bext TimeReference" : "tmcd track",
                      std::nullopt});
  return s;
}

TEST(Sync, DriftOfALongTakeIsFitted) {
  const Babble babble(62, 16000, 3);
  const double offset = 0.2375, drift = 60e-6;
  std::vector<formats::TakeStream> streams;
  streams.push_back(sound_stream(StreamKind::audio, "recorder.wav", babble, 62, 0, 0, 36000));
  streams.push_back(
      sound_stream(StreamKind::video, "cam.mov", babble, 60, offset, drift, 36000.24));
  TakeSync sync = sync_take(streams, at(rates::fps25));
  const StreamPlacement& cam = sync.streams[1];
  EXPECT_FALSE(cam.flagged) << cam.note;
  EXPECT_NEAR(cam.drift, drift, 3e-6) << cam.note;
  EXPECT_NEAR(cam.offset_s, offset, 0.0001);
  EXPECT_NE(cam.note.find("drift fitted over"), std::string::npos);
  // Without the fit, one match over the whole take would be off by the drift over half of it.
  SyncSettings no_drift = at(rates::fps25);
  no_drift.drift_min_span_s = 1000;
  TakeSync rigid = sync_take(streams, no_drift);
  EXPECT_DOUBLE_EQ(rigid.streams[1].drift, 0.0);
  EXPECT_GT(std::fabs(rigid.streams[1].offset_s - offset), 0.0005);
}

class SyncOfATake : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
    folders = take_folders(swh::testing::simulated_session());
    take = read_take(folders.front(), context);
  }
  formats::TakeStreamContext context{rates::fps25, Timecode::parse("00:00:00:00", rates::fps25)};
  std::vector<fs::path> folders;
  TakeFiles take;
};

TEST_F(SyncOfATake, CameraTimecodeAgainstItsSoundIsFlagged) {
  take.streams[1].starts[0].time_of_day_s += 0.12;  // three frames late, as a badly jammed camera
  TakeSync sync = sync_take(take.streams, at(rates::fps25));
  EXPECT_TRUE(sync.streams[1].flagged);
  EXPECT_TRUE(sync.flagged());
  EXPECT_NE(sync.streams[1].note.find("sound matches"), std::string::npos) << sync.streams[1].note;
  EXPECT_LE(sync.streams[1].confidence, 0.2);
  // Within a frame (beyond the label's own rounding to its frame) it is no disagreement.
  take.streams[1].starts[0].time_of_day_s -= 0.12 - 0.01;
  EXPECT_FALSE(sync_take(take.streams, at(rates::fps25)).streams[1].flagged);
}

TEST_F(SyncOfATake, BextAgainstLtcIsFlagged) {
  take.streams[0].starts[1].time_of_day_s += 0.2;
  TakeSync sync = sync_take(take.streams, at(rates::fps25));
  EXPECT_TRUE(sync.streams[0].flagged);
  EXPECT_NE(sync.streams[0].note.find("LTC on channel 2"), std::string::npos)
      << sync.streams[0].note;
}

TEST_F(SyncOfATake, StreamsOfDifferentTakesDoNotOverlap) {
  ASSERT_GE(folders.size(), 3u);
  TakeFiles other = read_take(folders[2], context);
  std::vector<formats::TakeStream> mixed = {
      take.streams[0], other.streams[2]};  // this take's audio, another's markers
  try {
    sync_take(mixed, at(rates::fps25));
    FAIL() << "synced files of two takes";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::invalid_argument);
    EXPECT_NE(std::string(e.what()).find("do not overlap"), std::string::npos) << e.what();
  }
}

TEST_F(SyncOfATake, SkeletonWithoutItsMarkersIsPlacedWithLowConfidence) {
  std::vector<formats::TakeStream> streams = {take.streams[0], take.streams[3]};
  TakeSync sync = sync_take(streams, at(rates::fps25));
  EXPECT_DOUBLE_EQ(sync.streams[1].offset_s, 0.0);
  EXPECT_LT(sync.streams[1].confidence, 0.5);
  EXPECT_NE(sync.streams[1].note.find("no timecode"), std::string::npos);
}

TEST_F(SyncOfATake, MarkersNeedTheMocapOrigin) {
  formats::TakeStreamContext no_origin{rates::fps25, std::nullopt};
  formats::TakeStream markers =
      formats::read_take_stream(take.streams[2].path, take.streams[2].file_name, no_origin);
  EXPECT_TRUE(markers.starts.empty());
  EXPECT_NE(markers.timecode_problem.find("--mocap-origin"), std::string::npos);
  TakeSync sync = sync_take({take.streams[0], markers}, at(rates::fps25));
  EXPECT_TRUE(sync.streams[1].flagged);
  EXPECT_EQ(sync.streams[1].method, "unplaced");
}

TEST_F(SyncOfATake, CameraWithoutTimecodeIsPlacedBySoundAlone) {
  take.streams[1].starts.clear();
  TakeSync sync = sync_take(take.streams, at(rates::fps25));
  EXPECT_NEAR(sync.streams[1].offset_s, take.truth["streams"]["video"]["offset_s"].get<double>(),
              0.001);
  EXPECT_NE(sync.streams[1].method.find("no recorded timecode"), std::string::npos);
}

}  // namespace
}  // namespace swh::ingest
