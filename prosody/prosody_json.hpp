// The prosody analyses as JSON: what `swh gestures | pitch --json` print.
//
//   nlohmann::json j = effort.hands;                 // [{side, points, peak_speed_m_s}]
//   nlohmann::json g = propose_gestures(effort);     // [{side, stroke_peak_s, ..., hold}]
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "prosody/effort.hpp"
#include "prosody/gestures.hpp"
#include "prosody/pitch.hpp"

namespace swh::prosody {

void to_json(nlohmann::json& json, Side side);
// The hand's points and its peak speed; not its per-frame series.
void to_json(nlohmann::json& json, const HandEffort& hand);
void to_json(nlohmann::json& json, const TrackGap& gap);
// Each phase as its [start, end] in seconds.
void to_json(nlohmann::json& json, const GestureProposal& gesture);
void to_json(nlohmann::json& json, const PitchFrame& frame);

}  // namespace swh::prosody
