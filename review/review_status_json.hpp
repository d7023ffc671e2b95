// A session's review status as JSON: what `swh review status --json` prints and the studio's
// session overview shows.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "review/review_status.hpp"

namespace swh::review {

// {take, proposed, phrases, phrases_with_accent, phrases_classified, proposals, decided,
//  conflicts, done}
void to_json(nlohmann::json& json, const TakeReview& take);
// {takes[...], analysts{NAME: changes}}
void to_json(nlohmann::json& json, const SessionReview& review);

}  // namespace swh::review
