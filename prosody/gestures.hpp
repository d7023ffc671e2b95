// Gesture proposals from a hand's effort (prosody/effort.hpp), for analysts to confirm: each
// stroke candidate — a peak of the hand's kinetic energy that no stronger one within 0.3 s
// outdoes — with its score and its phases in ELAN's gesture vocabulary (preparation, stroke,
// hold, retraction), cut where the hand's speed comes to its lows around it.
//
//   for (const GestureProposal& g : propose_gestures(effort)) g.stroke_peak_s;
#pragma once

#include <array>
#include <cstddef>
#include <string_view>
#include <utility>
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

// A gesture's phases in time order (Kita, van Gijn & van der Hulst 1998), by the names the
// catalog, the review files and the plots give them.
inline constexpr std::array<std::string_view, 4> kGesturePhaseNames = {"preparation", "stroke",
                                                                       "hold", "retraction"};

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

// Where a hand is calmest near a join of two phrases: the synthesis blends one phrase's motion
// into the next's there.
struct TransitionPoint {
  Side side = Side::left;
  std::size_t join = 0;  // between phrase `join` and `join + 1`
  double time_s = 0;     // from the motion's first frame
  double score = 0;      // 1 − its energy over the hand's 99th-percentile energy, 0–1
};

// `phrases`: [start, end] seconds on the motion's clock, in order; each join is looked at
// within `reach_s` of the middle of the pause between the two phrases.
std::vector<TransitionPoint> propose_transitions(
    const Effort& effort, const std::vector<std::pair<double, double>>& phrases,
    double reach_s = 0.3);

}  // namespace swh::prosody
