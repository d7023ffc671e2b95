// The per-frame sidecar: written a line at a time, read back whole, a last line cut by a kill
// left out, anything else that is not a sidecar refused with its line and column.
#include "capture/frame_sidecar.hpp"

#include <gtest/gtest.h>

#include "swh/error.hpp"

namespace swh::capture {
namespace {

FrameSidecar three_frames() {
  FrameSidecar s;
  s.camera = "cam1 (serial GV01)";
  s.clock = ClockSource::camera;
  s.nominal_fps = 30;
  s.session_rate = rates::fps29_97_df;
  s.utc_offset_s = 3600;
  s.frames.push_back(
      {1, 1'000'000'000, 1'765'958'400'123'456'789, 43200.123457, "12:00:00;03", 0, false});
  s.frames.push_back(
      {3, 1'066'666'666, 1'765'958'400'190'123'456, 43200.190123, "12:00:00;05", 1, true});
  s.frames.push_back(
      {4, std::nullopt, 1'765'958'400'223'456'789, 43200.223457, "12:00:00;06", 0, false});
  return s;
}

std::string text_of(const FrameSidecar& s) {
  std::string text = sidecar_header(s);
  for (const FrameRecord& f : s.frames) text += sidecar_line(f);
  return text;
}

TEST(FrameSidecar, WrittenAndReadBack) {
  const FrameSidecar s = three_frames();
  const std::string text = text_of(s);
  EXPECT_NE(
      text.find("3,1066666666,1765958400190123456,43200.190123,12:00:00;05,lost 1 incomplete\n"),
      std::string::npos)
      << text;
  const SidecarRead read = parse_sidecar(text, "cam1.frames.csv");
  EXPECT_FALSE(read.cut_short);
  EXPECT_EQ(read.sidecar.camera, s.camera);
  EXPECT_EQ(read.sidecar.clock, ClockSource::camera);
  EXPECT_EQ(read.sidecar.nominal_fps, 30);
  EXPECT_EQ(read.sidecar.session_rate, rates::fps29_97_df);
  EXPECT_EQ(read.sidecar.utc_offset_s, 3600);
  ASSERT_EQ(read.sidecar.frames.size(), 3u);
  const FrameRecord& f = read.sidecar.frames[1];
  EXPECT_EQ(f.frame_id, 3u);
  EXPECT_EQ(f.device_ns, 1'066'666'666);
  EXPECT_EQ(f.host_ns, 1'765'958'400'190'123'456);
  EXPECT_DOUBLE_EQ(f.time_of_day_s, 43200.190123);
  EXPECT_EQ(f.timecode, "12:00:00;05");
  EXPECT_EQ(f.lost_before, 1u);
  EXPECT_TRUE(f.incomplete);
  EXPECT_FALSE(read.sidecar.frames[2].device_ns);
  EXPECT_EQ(read.sidecar.frames_lost(), 1u);
  // The clock is fitted to whole frames with camera times: frame 3 came incomplete, frame 4
  // without a camera time.
  ASSERT_EQ(read.sidecar.clock_samples().size(), 1u);
  EXPECT_EQ(read.sidecar.clock_samples()[0].device_ns, 1'000'000'000);
}

TEST(FrameSidecar, ALineCutByAKillIsLeftOut) {
  std::string text = text_of(three_frames());
  text.resize(text.size() - 10);
  const SidecarRead read = parse_sidecar(text, "cam1.frames.csv");
  EXPECT_TRUE(read.cut_short);
  EXPECT_EQ(read.sidecar.frames.size(), 2u);
  // A header cut short is no sidecar at all.
  EXPECT_THROW(parse_sidecar(text.substr(0, 30), "cam1.frames.csv"), Error);
}

TEST(FrameSidecar, WhatIsNotASidecarIsRefusedWithItsPlace) {
  const std::string good = text_of(three_frames());
  auto error_of = [](const std::string& text) -> Error {
    try {
      parse_sidecar(text, "x.frames.csv");
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return Error(Errc::unsupported, "accepted");
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_EQ(error_of("frame,device_ns\n").where().line, 1);
  EXPECT_EQ(error_of(replaced("clock camera clock", "clock sundial")).where().line, 2);
  EXPECT_EQ(error_of(replaced("nominal_fps 30", "nominal_fps -3")).where().line, 2);
  EXPECT_EQ(error_of(replaced("session_rate 29.97df", "session_rate 29.97")).where().line, 2);
  EXPECT_EQ(error_of(replaced("utc_offset_s 3600", "utc_offset_s 99999")).where().line, 2);
  const Error id = error_of(replaced("\n3,1066666666", "\n3x,1066666666"));
  EXPECT_EQ(id.where().line, 5);
  EXPECT_EQ(id.where().column, 1);
  EXPECT_EQ(error_of(replaced(",lost 1 incomplete", ",lost many")).where().line, 5);
  EXPECT_EQ(error_of(replaced(",lost 1 incomplete", ",dropped")).where().line, 5);
  EXPECT_EQ(error_of(replaced("43200.190123", "90000")).where().column, 34);
  EXPECT_EQ(error_of(replaced("\n4,,", "\n2,,")).where().line, 6) << "frames go forward";
  EXPECT_EQ(error_of(replaced(",12:00:00;06,", ",")).where().line, 6);
}

}  // namespace
}  // namespace swh::capture
