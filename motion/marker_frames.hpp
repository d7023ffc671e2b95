// A take's markers as the solver reads them: per frame, the position of each marker of the
// set (in the set's order) in millimetres, in the skeleton's frame (y up, as BVH), or unseen.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/point_tracks.hpp"
#include "motion/marker_set.hpp"

namespace swh::motion {

// Which axis of the capture's lab points up: Vicon and most optical systems write z.
enum class LabUp { z, y };

struct MarkerFrames {
  double rate_hz = 0;
  std::size_t frames = 0;
  std::size_t markers = 0;
  // The prefix of the tracks' labels the set was bound to ("Nick01" of "Nick01:LFHD"); empty
  // when they carry none: which performer the markers are.
  std::string subject;
  std::vector<Eigen::Vector3d> positions_mm;  // frame-major
  std::vector<char> seen;

  const Eigen::Vector3d* frame(std::size_t f) const { return positions_mm.data() + f * markers; }
  const char* seen_in(std::size_t f) const { return seen.data() + f * markers; }
};

// Throws swh::Error (invalid_argument) when the tracks lack markers of the set, naming them, or
// hold several subjects and `subject` names none of them.
MarkerFrames marker_frames(const PointTracks& tracks, const MarkerSet& set, LabUp up = LabUp::z,
                           const std::string& subject = {});

}  // namespace swh::motion
