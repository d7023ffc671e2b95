// A take's markers solved into skeleton motion: inverse kinematics frame by frame on a
// calibrated performer (motion/subject_calibration.hpp), written as BVH on the template's
// hierarchy — the skeleton the synthesis blends — with each frame's residual and confidence.
//
//   Calibration c = calibrate_subject(skeleton, plug_in_gait_full_body(), frames);
//   SolvedTake solved = solve_take(c.subject, skeleton, frames, {}, c.poses);
//   formats::write_bvh_file(solved.bvh, "take7.solved.bvh");
#pragma once

#include <string>
#include <vector>

#include "formats/bvh.hpp"
#include "motion/inverse_kinematics.hpp"
#include "motion/marker_frames.hpp"

namespace swh::motion {

// A marker whose place on its segment changed since the calibration (re-taped between takes).
struct MovedMarker {
  std::string label;
  double rms_mm = 0;    // its residual at the calibration's place
  double moved_mm = 0;  // from that place to the one this take shows
};

struct SolvedTake {
  // The template's joints and channels; its unit the template's own on this performer
  // (`mm_per_unit`), so that the body stands as tall, in units, as the template does.
  formats::BvhMotion bvh;
  double mm_per_unit = 1;
  std::vector<FrameFit> frames;
  std::vector<double> marker_rms_mm;  // per marker of the set, over the frames it was seen
  double rms_mm = 0;                  // over every seen marker of every frame
  // Markers found moved (their residual far above what the calibration left them), placed
  // again from the poses the other markers decide, the take then solved with them there; and
  // the subject with those places.
  std::vector<MovedMarker> moved;
  Subject subject;
};

// `starts`: poses of the performer (the calibration's) to try for the first frame beside the
// rest pose.
SolvedTake solve_take(const Subject& subject, const formats::BvhMotion& skeleton,
                      const MarkerFrames& frames, const IkOptions& options = {},
                      const std::vector<BodyPose>& starts = {});

}  // namespace swh::motion
