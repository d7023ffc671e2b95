#include "review/review_status_json.hpp"

#include <nlohmann/json.hpp>

namespace swh::review {

void to_json(nlohmann::json& json, const TakeReview& t) {
  json = {{"take", t.take},
          {"proposed", t.proposed},
          {"phrases", t.phrases},
          {"phrases_with_accent", t.phrases_with_accent},
          {"phrases_classified", t.phrases_classified},
          {"proposals", t.proposals},
          {"decided", t.decided},
          {"conflicts", t.conflicts},
          {"done", t.done()}};
}

void to_json(nlohmann::json& json, const SessionReview& review) {
  json = {{"takes", review.takes}, {"analysts", review.analysts}};
}

}  // namespace swh::review
