// The motion of an utterance (paper, section 3.3.2): each phrase's motion unit time-warped so
// that its first and last effort peaks meet the first and last pitch peaks of the speech (its
// phrase's ends meet the phrase's ends), and successive units blended across an overlay window
// centred on the speech join — joint rotations by quaternion slerp, the second clip translated
// so that the foot planted at the window's centre stays where the first clip had it. Successive
// motions recorded contiguously are not blended: the recording is played through the gap.
//
//   MotionTrack motion = perform_motion(file, library, plan, speech, {});
//   motion.bvh.frame_count; motion.warps[p].to_target(stroke_in_clip_s)
#pragma once

#include <vector>

#include "formats/bvh.hpp"
#include "synth/plan.hpp"
#include "synth/speech_track.hpp"
#include "synth/time_warp.hpp"
#include "synth/unit_library.hpp"
#include "unitdb/unit_database.hpp"

namespace swh::synth {

// The overlay window of each blend is the unit library's (LibraryOptions::overlay_s): the joint
// cost compared the poses across that very window.
struct MotionOptions {
  // At the utterance's start and end the motion is played, not blended: it is never warped
  // faster than this (the speech is given silence instead).
  double max_speedup = 1.25;
};

struct MotionTrack {
  formats::BvhMotion bvh;       // on the first unit's skeleton, at its frame rate
  std::vector<TimeWarp> warps;  // per phrase: its clip's clock → the utterance's clock
  std::vector<unitdb::MotionUnit> units;
  std::vector<double> blend_centres_s;  // per join of two phrases
  // Per join: the second motion continues the first's recording, which is played through the
  // gap instead of blending.
  std::vector<bool> bridged;
  // Silence the speech needs before and after so that the motion is never warped faster than
  // the limit; realize() adds it and performs the motion again.
  double silence_before_s = 0, silence_after_s = 0;
};

// Throws swh::Error (unsupported) when the chosen motions are on different skeletons or rates.
MotionTrack perform_motion(unitdb::UnitDatabase& file, const UnitLibrary& library,
                           const UtterancePlan& plan, const SpeechTrack& speech,
                           const MotionOptions& options);

}  // namespace swh::synth
