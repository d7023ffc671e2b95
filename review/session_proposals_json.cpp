#include "review/session_proposals_json.hpp"

#include <nlohmann/json.hpp>

namespace swh::review {

void to_json(nlohmann::json& json, const TakeProposals& take) {
  json = {{"take", take.take},       {"proposed", take.proposed},       {"skipped", take.skipped},
          {"decided", take.decided}, {"phrases", take.phrases},         {"accents", take.accents},
          {"strokes", take.strokes}, {"transitions", take.transitions}, {"notes", take.notes}};
}

}  // namespace swh::review
