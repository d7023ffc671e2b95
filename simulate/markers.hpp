// Optical markers for the capture simulator: a full-body marker set (Plug-in Gait labels) placed
// on the segments of the simulated skeleton, sampled at the motion's 120 Hz in millimetres,
// with measurement noise and a few occlusion gaps, as a Vicon system would deliver them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formats/bvh.hpp"
#include "formats/c3d.hpp"

namespace swh::simulate {

struct OcclusionGap {
  std::string marker;
  std::int64_t first_frame = 0;  // 0-based within the take
  std::int64_t frame_count = 0;
};

struct SimulatedMarkers {
  formats::C3dFile c3d;
  std::vector<OcclusionGap> gaps;
  double millimetres_per_unit = 1;  // the skeleton's units scaled to a 1.75 m performer
};

// `first_frame` is recorded as the C3D's first frame (the take's start timecode at 120 Hz).
// Throws swh::Error (invalid_argument) for a skeleton without the CMU joints it needs.
SimulatedMarkers place_markers(const formats::BvhMotion& motion, std::int64_t first_frame,
                               std::uint64_t seed);

}  // namespace swh::simulate
