// The camcorder of a simulated take: a stick figure of the performer's skeleton with burned-in
// timecode, at 25 or 29.97 fps, with its own scratch audio (the speech and room noise), a start
// offset and a small clock drift against the audio recorder, and its timecode in the container
// (a QuickTime tmcd track), as a real camcorder delivers a take.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/frame_rate.hpp"
#include "core/timecode.hpp"
#include "formats/bvh.hpp"

namespace swh::simulate {

struct CamcorderOptions {
  FrameRate rate = rates::fps25;
  double offset_s = 0.2;      // the camera's first frame, after the recorder's first sample
  double drift = 50e-6;       // the camera clock runs this fraction fast
  double motion_start_s = 0;  // the motion's first frame, after the recorder's first sample
  int width = 320, height = 240;
};

struct CamcorderTruth {
  Timecode start;  // the camera's timecode at its first frame
  std::int64_t frames = 0;
  double offset_s = 0, drift = 0;
};

// Writes a MOV (MPEG-4 video, 16-bit PCM mono audio, tmcd). `recorder_start` is the audio
// recorder's timecode at sample 0 of `speech` (48 kHz); `motion` shares that origin.
CamcorderTruth write_camcorder_take(const std::string& path, const formats::BvhMotion& motion,
                                    const std::vector<float>& speech,
                                    const Timecode& recorder_start, const CamcorderOptions& options,
                                    std::uint64_t seed);

}  // namespace swh::simulate
