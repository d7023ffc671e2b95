// Motion effort of the hands, per frame, from marker or joint positions: the speed and
// acceleration of each hand's centre and the kinetic energy of the hand segment per kilogram
// of body mass (Winter's anthropometric table: a hand is 0.6% of the body), after the
// positions are low-pass filtered forwards and backwards (no delay: peaks keep their times).
// Frames where a marker was not seen are interpolated from its neighbours and reported.
//
//   Effort e = motion_effort(formats::point_tracks(formats::read_c3d("take.c3d")));
//   e.hands[0].energy[f]   // J/kg at frame f; e.hands[0].side is left or right
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/point_tracks.hpp"
#include "swh/enum_names.hpp"

namespace swh::prosody {

enum class Side { left, right };
inline constexpr EnumNames<Side, 2> kSideNames{"side", {"left", "right"}};

struct EffortOptions {
  // The points of the hands, by label; empty: found by their names (see hand_points).
  std::vector<std::string> left_hand, right_hand;
  double cutoff_hz = 6;  // of the positions' low-pass: gestures move below it, jitter above
  double hand_mass_fraction = 0.006;
};

struct TrackGap {
  std::string label;
  std::size_t first_frame = 0, frames = 0;  // interpolated (or held, at either end)
};

struct HandEffort {
  Side side = Side::left;
  std::vector<std::string> labels;   // the points whose centre is the hand
  std::vector<double> speed;         // m/s
  std::vector<double> acceleration;  // m/s², magnitude
  std::vector<double> energy;        // J/kg: ½ × hand mass fraction × speed²
  std::vector<bool> interpolated;    // a point of the hand was filled in at this frame
};

struct Effort {
  double rate_hz = 0;
  std::size_t frames = 0;
  std::vector<HandEffort> hands;
  std::vector<TrackGap> gaps;
  std::vector<std::string> notes;  // points never seen, hands not found
};

// The hand and wrist points among `labels`, by name: after any "Subject:" prefix, a side
// (L or R first, or Left/Right, l_/r_) and HAND, HAN, HND, FIN or WR (Vicon's LWRA, LFIN,
// A.R.T.'s LHAN, BVH's LeftHand, LeftWrist).
std::vector<std::size_t> hand_points(const std::vector<std::string>& labels, Side side);

// Throws swh::Error (invalid_argument) for tracks without a rate or frames, or a named point
// that is not among them; (not_found) when no hand point is found at all.
Effort motion_effort(const PointTracks& tracks, const EffortOptions& options = {});

}  // namespace swh::prosody
