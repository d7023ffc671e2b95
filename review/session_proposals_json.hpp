// What proposing did to each take, as JSON: what `swh propose --json` prints.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "review/session_proposals.hpp"

namespace swh::review {

// {take, proposed, skipped, decided, phrases, accents, strokes, transitions, notes}
void to_json(nlohmann::json& json, const TakeProposals& take);

}  // namespace swh::review
