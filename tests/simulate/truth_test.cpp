// truth.json read back as written, and a damaged one refused naming the file.
#include "simulate/truth.hpp"

#include <gtest/gtest.h>

#include "core/file.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::simulate {
namespace {

class TruthFile : public swh::testing::TempFolderTest {};

TakeTruth a_take() {
  TakeTruth t;
  t.take = "L002_T01";
  t.line = 2;
  t.take_number = 1;
  t.line_id = "s2";
  t.text = "hello there";
  t.synthetic = "everything";
  t.speech_style = {150, 40, 60, 300};
  t.start_timecode = "10:00:00:00";
  t.timecode_rate = "25";
  t.samples_since_midnight = 1728000000;
  t.streams[StreamKind::audio] = {"L002_T01.wav", 0, 0, {{"sample_rate", 48000}}};
  t.streams[StreamKind::video] = {"L002_T01_cam.mov", 0.25, 3e-5, {{"frames", 120}}};
  t.words = {{"hello", 0.5, 0.9, 0, true}, {"there", 0.9, 1.3, 0, false}};
  t.phones = {{"h", 0.5, 0.6, 0}};
  t.phrases = {{"e1", "hello there", 0.5, 1.3, 0, 0.62}};
  GestureTruth g;
  g.phrase = 0;
  g.gesture_class = GestureClass::expressive;
  g.key = "greet";
  g.arm = "left";
  g.preparation_start_s = 0.3;
  g.stroke_start_s = 0.5;
  g.stroke_peak_s = 0.6;
  g.stroke_end_s = 0.7;
  g.hold_end_s = 0.8;
  g.retraction_end_s = 1.1;
  g.jitter_s = -0.02;
  t.gestures = {g};
  return t;
}

TEST_F(TruthFile, ReadsBackWhatWasWritten) {
  const TakeTruth written = a_take();
  write_truth(path("truth.json"), written);
  const TakeTruth read = read_truth(path("truth.json"));
  EXPECT_EQ(read.take, written.take);
  EXPECT_EQ(read.speech_style.break_ms, 300);
  EXPECT_EQ(read.samples_since_midnight, 1728000000);
  ASSERT_EQ(read.streams.size(), 2u);
  EXPECT_EQ(read.streams.at(StreamKind::video).file, "L002_T01_cam.mov");
  EXPECT_DOUBLE_EQ(read.streams.at(StreamKind::video).drift, 3e-5);
  EXPECT_EQ(read.streams.at(StreamKind::video).facts.at("frames"), 120);
  ASSERT_EQ(read.words.size(), 2u);
  EXPECT_TRUE(read.words[0].accented);
  EXPECT_DOUBLE_EQ(read.phrases[0].accent_time_s, 0.62);
  ASSERT_EQ(read.gestures.size(), 1u);
  EXPECT_EQ(read.gestures[0].gesture_class, GestureClass::expressive);
  for (std::size_t p = 0; p < 4; ++p) {
    EXPECT_DOUBLE_EQ(read.gestures[0].phases()[p].start_s, written.gestures[0].phases()[p].start_s);
    EXPECT_DOUBLE_EQ(read.gestures[0].phases()[p].end_s, written.gestures[0].phases()[p].end_s);
  }
  EXPECT_NE(read_file(path("truth.json")).find("\"class\": \"expressive\""), std::string::npos);
}

TEST_F(TruthFile, ADamagedFileIsRefusedByName) {
  write_file(path("cut.json"), R"({"take": "L001_T01", "line": 1})");
  try {
    read_truth(path("cut.json"));
    FAIL() << "read a truth file without its words";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::parse_error);
    EXPECT_NE(std::string(e.what()).find("cut.json"), std::string::npos) << e.what();
  }
  write_truth(path("odd.json"), a_take());
  std::string text = read_file(path("odd.json"));
  text.replace(text.find("\"video\""), 7, "\"hologram\"");
  write_file(path("odd.json"), text);
  EXPECT_THROW(read_truth(path("odd.json")), Error) << "a stream kind swh does not know";
}

}  // namespace
}  // namespace swh::simulate
