#include "prosody/prosody_json.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

namespace swh::prosody {

void to_json(nlohmann::json& json, Side side) {
  json = kSideNames[side];
}

void to_json(nlohmann::json& json, const HandEffort& hand) {
  const auto fastest = std::max_element(hand.speed.begin(), hand.speed.end());
  json = {{"side", hand.side},
          {"points", hand.labels},
          {"peak_speed_m_s", fastest == hand.speed.end() ? 0.0 : *fastest}};
}

void to_json(nlohmann::json& json, const TrackGap& gap) {
  json = {{"point", gap.label}, {"first_frame", gap.first_frame}, {"frames", gap.frames}};
}

void to_json(nlohmann::json& json, const GestureProposal& gesture) {
  json = {{"side", gesture.side},
          {"stroke_peak_s", gesture.stroke_peak_s},
          {"score", gesture.score},
          {"preparation", {gesture.preparation_start_s, gesture.stroke_start_s}},
          {"stroke", {gesture.stroke_start_s, gesture.stroke_end_s}},
          {"hold", {gesture.stroke_end_s, gesture.hold_end_s}},
          {"retraction", {gesture.hold_end_s, gesture.retraction_end_s}}};
}

void to_json(nlohmann::json& json, const PitchFrame& frame) {
  json = {{"time_s", frame.time_s}, {"f0_hz", frame.f0_hz}, {"strength", frame.strength}};
}

}  // namespace swh::prosody
