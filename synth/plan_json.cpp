#include "synth/plan_json.hpp"

#include <nlohmann/json.hpp>

#include "swh/gesture_class.hpp"

namespace swh::synth {

nlohmann::json plan_json(const UnitLibrary& library, const UtterancePlan& plan) {
  nlohmann::json phrases = nlohmann::json::array();
  for (const PlannedPhrase& p : plan.phrases) {
    const SoundFeatures& s = library.sounds()[p.sound];
    const MotionFeatures& m = library.motions()[p.motion];
    phrases.push_back({{"edge", p.edge_id},
                       {"text", p.text},
                       {"sound",
                        {{"id", s.id},
                         {"session", s.origin.session},
                         {"take", s.origin.take},
                         {"phrase", s.origin.phrase},
                         {"of", p.sound_candidates}}},
                       {"motion",
                        {{"id", m.id},
                         {"session", m.origin.session},
                         {"take", m.origin.take},
                         {"phrase", m.origin.phrase},
                         {"edge", m.origin.edge_id},
                         {"class", gesture_class_name(m.gesture_class)},
                         {"of", p.motion_candidates}}},
                       {"delivery", p.delivery},
                       {"splice",
                        {{"joints", p.splice.joints},
                         {"pitch", p.splice.pitch},
                         {"outside", p.splice.outside}}}});
  }
  return {{"context", plan.context},
          {"strategy", plan.strategy},
          {"total", plan.total},
          {"states", plan.states},
          {"states_expanded", plan.states_expanded},
          {"wordings", plan.wordings_planned},
          {"phrases", phrases}};
}

}  // namespace swh::synth
