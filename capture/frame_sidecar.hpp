// The per-frame record a recorded camera file carries beside it (CAM.frames.csv): each frame's
// id, the camera's and the host's times, its place on the session clock and what happened to
// it. Written a line per frame as frames arrive (a kill loses at most the lines in hand);
// ingest reads it to place the video by the camera's clock.
//
//   # swh camera frames 1
//   # camera cam1; clock camera clock; nominal_fps 30; session_rate 25; utc_offset_s 3600
//   frame,device_ns,host_ns,time_of_day_s,timecode,flags
//   1,1000000000,1765958400123456789,43200.123457,12:00:00:03,
//   3,1066666666,1765958400190123456,43200.190123,12:00:00:04,lost 1
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "capture/camera_clock.hpp"
#include "core/frame_rate.hpp"

namespace swh::capture {

struct FrameRecord {
  std::uint64_t frame_id = 0;
  std::optional<std::int64_t> device_ns;
  std::int64_t host_ns = 0;
  double time_of_day_s = 0;       // on the session clock, at the time the recorder had fitted
  std::string timecode;           // its label at the session's rate
  std::uint64_t lost_before = 0;  // frames the camera sent that never came, just before it
  bool incomplete = false;        // written with packets missing (the gaps are black)
};

struct FrameSidecar {
  std::string camera;
  ClockSource clock = ClockSource::camera;
  double nominal_fps = 25;
  FrameRate session_rate = rates::fps25;
  int utc_offset_s = 0;  // the recorder's time zone: its times of day are real time plus this
  std::vector<FrameRecord> frames;

  // The clock samples of its whole frames, for a fit over the take (an incomplete frame came
  // late, after its packets' timeout, and its camera time may be the one its number implied).
  std::vector<ClockSample> clock_samples() const;
  // The camera's clock fitted over those. Throws swh::Error (parse_error) when there is no
  // whole frame to fit it to.
  CameraClockFit fit_clock(const std::string& source) const;
  std::uint64_t frames_lost() const;
};

// The header lines, then `sidecar_line` per frame.
std::string sidecar_header(const FrameSidecar& sidecar);
std::string sidecar_line(const FrameRecord& frame);

// Throws swh::Error (parse_error) naming the line and column for text that is not a sidecar;
// a last line cut short (a recorder killed mid-write) is left out, with `cut_short` set.
struct SidecarRead {
  FrameSidecar sidecar;
  bool cut_short = false;
};
SidecarRead parse_sidecar(std::string_view text, const std::string& source);

}  // namespace swh::capture
