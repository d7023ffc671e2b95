// Subject calibration: a performer's bone lengths and where each marker sits on its segment,
// estimated from any take of theirs (a range of motion is best) by least squares, as Vicon's
// subject calibration and OpenSim's scaling do. It alternates two exact steps over frames
// spread through the take: the poses by inverse kinematics with the body held, then the body
// with the poses held — linear in the bones' and the markers' offsets once the poses are
// fixed. First with one scale for the whole skeleton, then each bone its own offset (its
// length free, its direction drawn toward the template's); weak priors keep what the take's
// motion cannot tell apart (a bone that never bends against its parent) at the template's
// proportions and the markers' nominal places.
#pragma once

#include <string>
#include <vector>

#include "formats/bvh.hpp"
#include "motion/inverse_kinematics.hpp"
#include "motion/marker_frames.hpp"
#include "motion/marker_set.hpp"

namespace swh::motion {

struct CalibrationOptions {
  int max_frames = 200;          // spread evenly over the take
  double min_seen_share = 0.85;  // of the set's markers, for a frame to be used
  int rounds = 12;
  IkOptions ik;
};

struct SegmentLength {
  std::string from, to;  // joints: the segment of `from` ends at `to`
  double length_mm = 0;
};

struct Calibration {
  Subject subject;
  std::vector<SegmentLength> segments;
  std::vector<double> marker_rms_mm;  // per marker, over the frames used
  double rms_mm = 0;
  int frames_used = 0;
  int rounds = 0;
  // The performer's poses in the frames used: starts for solving a take's first frame.
  std::vector<BodyPose> poses;
};

// `skeleton`: the template whose hierarchy the performer's body takes (its frames unused).
// Throws swh::Error (invalid_argument) for a set whose segments the skeleton lacks, or a take
// with too few frames where enough markers are seen.
Calibration calibrate_subject(const formats::BvhMotion& skeleton, const MarkerSet& set,
                              const MarkerFrames& frames, const CalibrationOptions& options = {});

}  // namespace swh::motion
