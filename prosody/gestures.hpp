// Gesture proposals from a hand's effort (prosody/effort.hpp), for analysts to confirm: each
// stroke candidate — a peak of the hand's kinetic energy that no stronger one within 0.3 s
// outdoes — with its score and its phases in ELAN's gesture vocabulary (preparation, stroke,
// hold, retraction), cut where the hand's speed comes to its lows around it.
//
//   for (const GestureProposal& g : propose_gestures(effort)) g.stroke_peak_s;
#pragma once

#include <vector>

#include "prosody/effort.hpp"

namespace swh::prosody {

struct GestureOptions {
  double neighbourhood_s = 0.3;  // a stroke peak is the strongest within this, either side
  double min_peak = 0.3;         // of the hand's 99th-percentile speed: slower is not a stroke
  double still = 0.08;           // of a stroke's peak speed: the hand is holding below it
  // A movement ending at most this long before the stroke starts is its preparation.
  double preparation_pause_s = 0.15;
};

struct GestureProposal {
  Side side = Side::left;
  double stroke_peak_s = 0;
  double score = 0;  // the peak speed over the hand's 99th-percentile speed, at most 1
  // Phase boundaries in seconds from the motion's first frame; a phase that is absent has
  // its two ends equal.
  double preparation_start_s = 0, stroke_start_s = 0, stroke_end_s = 0, hold_end_s = 0,
         retraction_end_s = 0;
};

// Ordered by time, both hands together.
std::vector<GestureProposal> propose_gestures(const Effort& effort,
                                              const GestureOptions& options = {});

}  // namespace swh::prosody
