// A simulated session of the tutor grammar: one take per script line, files that the capture
// readers read, and timecode that matches the truth.
#include "simulate/session.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/file.hpp"
#include "formats/audio.hpp"
#include "formats/bvh.hpp"
#include "formats/c3d.hpp"
#include "formats/ltc.hpp"
#include "formats/video.hpp"
#include "support/temp_folder.hpp"

#include <cmath>
#include "formats/probe.hpp"

namespace swh::simulate {
namespace {

class Session : public swh::testing::TempFolderTest {
 protected:
  SimulateOptions options(const std::string& sub) const {
    SimulateOptions o;
    o.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
    o.out = path(sub);
    return o;
  }
};

TEST_F(Session, TutorTakesReadBackWithTheirTimecode) {
  int reported = 0;
  SimulatedSession session = simulate_session(options("a"), [&](int done, int total) {
    EXPECT_EQ(total, 4);
    reported = done;
  });
  EXPECT_EQ(reported, 4);
  ASSERT_EQ(session.takes.size(), 4u);
  nlohmann::json manifest = nlohmann::json::parse(read_file(session.manifest));
  EXPECT_EQ(manifest["takes"].size(), 4u);
  EXPECT_EQ(manifest["grammar_sha256"].get<std::string>().size(), 64u);
  for (const SimulatedTake& take : session.takes) {
    std::filesystem::path folder = std::filesystem::path(options("a").out) / take.folder;
    nlohmann::json truth = nlohmann::json::parse(read_file((folder / "truth.json").string()));
    std::string wav = (std::filesystem::path(options("a").out) / take.audio).string();
    // The recorder's metadata and its LTC channel both say the truth's start timecode.
    formats::AudioInfo info = formats::read_audio_info(wav);
    ASSERT_TRUE(info.start_timecode().has_value()) << info.timecode_problem();
    EXPECT_EQ(info.start_timecode()->timecode.to_string(), truth["timecode"]["start"])
        << take.folder;
    EXPECT_EQ(info.channels, 2);
    formats::LtcTrack ltc =
        formats::decode_ltc(formats::read_audio_channel(wav, 1), info.sample_rate);
    EXPECT_TRUE(ltc.events.empty());
    EXPECT_EQ(ltc.timecode_at_sample(0)->to_string(), truth["timecode"]["start"]) << take.folder;
    // swh probe reads every file of the take without a complaint.
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.path().extension() == ".json") continue;
      formats::ProbeReport probe = formats::probe_file(entry.path().string());
      EXPECT_FALSE(probe.streams.empty()) << entry.path();
      for (const std::string& w : probe.warnings) {
        // A few occluded marker samples are a note, not a warning; anything else is a fault.
        ADD_FAILURE() << entry.path() << ": " << w;
      }
    }
    // The motion spans the take at 120 fps, with a gesture whose stroke meets each accent.
    if (std::filesystem::exists(options("a").skeleton)) {
      formats::BvhMotion motion =
          formats::read_bvh((std::filesystem::path(options("a").out) / take.motion).string());
      EXPECT_NEAR(motion.frame_rate(), 120.0, 1e-6);
      EXPECT_NEAR(static_cast<double>(motion.frame_count) / 120.0, info.duration_s(), 1.0 / 120.0);
      ASSERT_FALSE(truth["gestures"].empty());
      for (const auto& g : truth["gestures"]) {
        const auto& phrase = truth["phrases"][g["phrase"].get<std::size_t>()];
        EXPECT_NEAR(g["stroke_peak_s"].get<double>(), phrase["accent_time_s"].get<double>(),
                    0.04 + 1e-9);
        EXPECT_TRUE(g["class"] == "descriptive" || g["class"] == "expressive");
      }
    }
    // The markers: a full-body set at 120 Hz whose first frame is the take's start, with the
    // occlusion gaps the truth lists.
    if (std::filesystem::exists(options("a").skeleton)) {
      formats::C3dFile c3d =
          formats::read_c3d((std::filesystem::path(options("a").out) / take.markers).string());
      EXPECT_TRUE(c3d.warnings.empty()) << c3d.warnings.front();
      EXPECT_EQ(c3d.point_count(), truth["streams"]["markers"]["markers"].get<std::size_t>());
      EXPECT_EQ(c3d.first_frame, truth["streams"]["markers"]["first_frame"].get<std::int64_t>());
      EXPECT_DOUBLE_EQ(c3d.point_rate, 120.0);
      EXPECT_GE(c3d.point_index("RWRA"), 0);
      for (const auto& gap : truth["streams"]["markers"]["gaps"]) {
        std::size_t marker = static_cast<std::size_t>(c3d.point_index(gap["marker"]));
        EXPECT_FALSE(c3d.valid(gap["first_frame"].get<std::int64_t>(), marker));
      }
      // The head rides about 1.6–1.8 m above the lab floor.
      EXPECT_NEAR(c3d.point(0, static_cast<std::size_t>(c3d.point_index("LFHD")))[2], 1700, 200);
    }
    // The camcorder: its tmcd track says the truth's camera start, its frames and its audio are
    // there, and its offset and drift are those the truth records.
    if (std::filesystem::exists(options("a").skeleton)) {
      std::string mov = (std::filesystem::path(options("a").out) / take.video).string();
      formats::VideoInfo video = formats::read_video_info(mov);
      ASSERT_TRUE(video.start_timecode().has_value()) << video.timecode_problem();
      EXPECT_EQ(video.start_timecode()->to_string(), truth["streams"]["video"]["start"]);
      EXPECT_EQ(video.timecode_origin, "tmcd track");
      EXPECT_EQ(video.video->frames, truth["streams"]["video"]["frames"].get<std::int64_t>());
      EXPECT_GT(truth["streams"]["video"]["offset_s"].get<double>(), 0.09);
      EXPECT_LE(std::fabs(truth["streams"]["video"]["drift"].get<double>()), 80e-6);
      formats::VideoAudio sound = formats::read_video_audio(mov);
      EXPECT_EQ(sound.sample_rate, 48000);
      EXPECT_NEAR(static_cast<double>(sound.mono.size()) / 48000.0,
                  static_cast<double>(video.video->frames) / 25.0, 0.05);
    }
    // Words and phrases of the line, in order, inside the take.
    EXPECT_EQ(truth["phrases"].size(), 3u) << "the frame, the predicate and the action";
    double previous = 0;
    for (const auto& word : truth["words"]) {
      EXPECT_GE(word["start_s"].get<double>(), previous);
      previous = word["end_s"].get<double>();
    }
    EXPECT_LT(previous, info.duration_s());
    for (const auto& phrase : truth["phrases"]) {
      EXPECT_GT(phrase["accent_time_s"].get<double>(), phrase["start_s"].get<double>());
      EXPECT_LT(phrase["accent_time_s"].get<double>(), phrase["end_s"].get<double>());
    }
  }
  // Takes follow each other on the session clock.
  for (std::size_t i = 1; i < session.takes.size(); ++i)
    EXPECT_GT(session.takes[i].start.frame_count(), session.takes[i - 1].start.frame_count());
}

TEST_F(Session, TheSameSeedGivesTheSameSession) {
  SimulatedSession a = simulate_session(options("a"));
  SimulatedSession b = simulate_session(options("b"));
  ASSERT_EQ(a.takes.size(), b.takes.size());
  for (std::size_t i = 0; i < a.takes.size(); ++i) {
    EXPECT_EQ(read_file(options("a").out + "/" + a.takes[i].audio),
              read_file(options("b").out + "/" + b.takes[i].audio))
        << a.takes[i].folder;
  }
  SimulateOptions drop = options("c");
  drop.rate = rates::fps29_97_df;
  drop.start = "00:59:50;00";
  SimulatedSession c = simulate_session(drop);
  formats::AudioInfo info = formats::read_audio_info(drop.out + "/" + c.takes.back().audio);
  EXPECT_EQ(info.start_timecode()->timecode, c.takes.back().start);
  EXPECT_TRUE(c.takes.back().start.rate.drop_frame);
}

TEST_F(Session, RealtimeFilesGrowWhileTheTakeIsRecorded) {
  SimulateOptions o = options("drop");
  o.realtime = true;
  o.speed = 8;  // four takes of about 6 s each, in about 3 s
  std::atomic<bool> finished = false;
  std::atomic<bool> saw_growing = false;
  // The watcher allocates nothing while the simulator forks espeak-ng's processes (a fork can
  // copy an allocator lock another thread holds; ASan's allocator does not guard against it).
  const std::filesystem::path wav =
      std::filesystem::path(o.out) / "S01_L001_T01" / "S01_L001_T01.wav";
  std::thread watcher([&] {
    std::uintmax_t last = 0;
    while (!finished) {
      std::error_code ec;
      std::uintmax_t size = std::filesystem::file_size(wav, ec);
      if (!ec && size > 0 && last > 0 && size > last) saw_growing = true;
      if (!ec) last = size;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  SimulatedSession session = simulate_session(o);
  finished = true;
  watcher.join();
  EXPECT_TRUE(saw_growing) << "the recorder's file grew while it was delivered";
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(o.out) / ".staging"));
  for (const SimulatedTake& take : session.takes) {
    EXPECT_TRUE(formats::read_audio_info(o.out + "/" + take.audio).start_timecode().has_value());
    EXPECT_TRUE(std::filesystem::exists(o.out + "/" + take.folder + "/truth.json"));
  }
}

TEST_F(Session, HoursRepeatTheScriptWithFreshRenditions) {
  SimulateOptions o = options("long");
  o.hours = 40.0 / 3600.0;  // forty seconds: more than one pass of the four lines
  SimulatedSession session = simulate_session(o);
  ASSERT_GT(session.takes.size(), 4u);
  double total = 0;
  for (const SimulatedTake& take : session.takes) total += take.duration_s;
  EXPECT_GE(total, 40.0);
  EXPECT_EQ(session.takes[4].line, session.takes[0].line);
  EXPECT_EQ(session.takes[4].take, 2) << "the second pass records second takes";
  EXPECT_NE(read_file(o.out + "/" + session.takes[0].audio),
            read_file(o.out + "/" + session.takes[4].audio));
}

}  // namespace
}  // namespace swh::simulate
