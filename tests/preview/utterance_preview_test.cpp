// The preview video of an utterance, read back by FFmpeg: H.264 and AAC of the utterance's
// length, the audio the utterance's, the skeleton moving and the cursor advancing in its pixels.
#include "preview/utterance_preview.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "formats/video.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::preview {
namespace {

namespace fs = std::filesystem;

const std::string kCmuWalk = "/usr/share/assimp/models/BVH/01_01.bvh";

nlohmann::json two_phrase_timeline(double duration) {
  return {{"duration_s", duration},
          {"phrases",
           {{{"text", "you waited too long"},
             {"start_s", 0.2},
             {"end_s", 1.1},
             {"pitch_peaks_s", {0.8}},
             {"words", {{{"text", "you"}, {"start_s", 0.2}, {"end_s", 0.4}}}},
             {"gesture", {{"stroke", 0.8}}}},
            {{"text", "to grab the board"},
             {"start_s", 1.3},
             {"end_s", 1.9},
             {"pitch_peaks_s", {1.6}},
             {"words", nlohmann::json::array()}}}}};
}

class UtterancePreview : public swh::testing::TempFolderTest {};

TEST_F(UtterancePreview, AnMp4OfTheUtteranceWhoseSkeletonMovesAndCursorAdvances) {
  if (!fs::exists(kCmuWalk)) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  formats::BvhMotion walk = formats::read_bvh(kCmuWalk);
  walk.frame_count = std::min<std::size_t>(walk.frame_count, 240);  // 2 s at 120 fps
  walk.values.resize(walk.frame_count * walk.channel_count);
  std::vector<float> speech(2 * 48000);
  for (std::size_t i = 0; i < speech.size(); ++i)
    speech[i] = static_cast<float>(
        0.3 * std::sin(2 * std::numbers::pi * 220 * static_cast<double>(i) / 48000));
  const std::string mp4 = path("u.mp4");
  PreviewOptions o;
  o.width = 640;
  o.height = 360;
  write_utterance_preview(walk, speech, 48000, two_phrase_timeline(2.0), mp4, o);

  const formats::VideoInfo info = formats::read_video_info(mp4);
  ASSERT_TRUE(info.video && info.audio);
  EXPECT_EQ(info.video->codec, "h264");
  EXPECT_EQ(info.video->width, 640);
  EXPECT_EQ(info.audio->codec, "aac");
  EXPECT_EQ(info.audio->sample_rate, 48000);
  EXPECT_NEAR(info.video->duration_s, 2.0, 0.05);
  EXPECT_NEAR(info.audio->duration_s, 2.0, 0.05);
  // The audio is the utterance's: a 220 Hz tone, as loud (AAC keeps it within a dB).
  const formats::VideoAudio heard = formats::read_video_audio(mp4);
  double energy = 0;
  for (std::size_t i = 4800; i < 86400 && i < heard.mono.size(); ++i)
    energy += heard.mono[i] * heard.mono[i];
  EXPECT_NEAR(10 * std::log10(energy / 81600), 10 * std::log10(0.045), 1.0);

  formats::VideoFrameReader frames(mp4);
  cv::Mat frame, early, late;
  double t = 0;
  while (frames.next(frame, t)) {
    if (early.empty() && t >= 0.3) early = frame.clone();
    if (late.empty() && t >= 1.5) late = frame.clone();
  }
  EXPECT_NEAR(static_cast<double>(frames.index()), 60, 1) << "30 fps for 2 s";
  ASSERT_FALSE(early.empty());
  ASSERT_FALSE(late.empty());
  // The cursor: the red column in the timeline's bottom row.
  const auto cursor = [](const cv::Mat& f) {
    const int row = f.rows - 4;
    for (int x = 0; x < f.cols; ++x) {
      const cv::Vec3b p = f.at<cv::Vec3b>(row, x);
      if (p[2] > 180 && p[1] < 90 && p[0] < 130) return x;
    }
    return -1;
  };
  const int from = cursor(early), to = cursor(late);
  EXPECT_GT(from, 0);
  // 1.2 s apart on a strip of 540 pixels for 2 s.
  EXPECT_NEAR(to - from, 1.2 / 2.0 * 540, 12);
  // The skeleton's area changed between the two moments: the walk moved.
  const cv::Rect body(0, 50, 640, 360 - 110 - 50);
  cv::Mat difference;
  cv::absdiff(early(body), late(body), difference);
  cv::cvtColor(difference, difference, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(difference > 40), 300);
}

TEST_F(UtterancePreview, RefusesWhatIsNotAnUtterance) {
  formats::BvhMotion empty;
  EXPECT_THROW(write_utterance_preview(empty, {}, 48000, two_phrase_timeline(1), path("a.mp4"), {}),
               Error);
  if (!fs::exists(kCmuWalk)) return;
  const formats::BvhMotion walk = formats::read_bvh(kCmuWalk);
  EXPECT_THROW(
      write_utterance_preview(walk, {}, 48000, nlohmann::json::object(), path("b.mp4"), {}), Error);
  nlohmann::json strange = two_phrase_timeline(1);
  strange["phrases"][0]["start_s"] = "soon";
  EXPECT_THROW(write_utterance_preview(walk, {}, 48000, strange, path("d.mp4"), {}), Error);
  EXPECT_FALSE(fs::exists(path("d.mp4"))) << "nothing half-written is left";
  PreviewOptions odd;
  odd.width = 641;
  EXPECT_THROW(write_utterance_preview(walk, {}, 48000, two_phrase_timeline(1), path("c.mp4"), odd),
               Error);
  EXPECT_FALSE(fs::exists(path("c.mp4"))) << "nothing half-written is left";
}

}  // namespace
}  // namespace swh::preview
