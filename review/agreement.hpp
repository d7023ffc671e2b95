// Agreement between two analysts on a session (`swh review agreement`): each analyst's own
// decisions — the latest change each of them made to an item — compared phrase by phrase. Per
// tier (pitch accents, strokes), the share of the phrases both decided in whose points the two
// agree: the same number placed, each within the tolerance of the other's (strokes on the same
// hand); for the gesture classes, the share the two gave the same and Cohen's kappa. Every
// phrase they differ on is listed for a third look.
//
//   Agreement a = review_agreement(store, "day1", "ana", "ben");
//   a.accents.share(), a.classes.kappa, a.disagreements
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "store/store.hpp"

namespace swh::review {

struct TierAgreement {
  std::size_t phrases = 0;  // decided by both (a change to an item of the tier in the phrase)
  std::size_t agreed = 0;
  double share() const {
    return phrases ? static_cast<double>(agreed) / static_cast<double>(phrases) : 0;
  }
};

struct ClassAgreement {
  std::size_t phrases = 0;  // classified by both
  std::size_t agreed = 0;
  // Cohen's kappa: (agreed share - chance's) / (1 - chance's); 1 when both gave one class to
  // every phrase and agreed, 0 with no phrase to compare.
  double kappa = 0;
};

struct Disagreement {
  std::string take;
  int phrase = 0;
  std::string tier;  // "pitch accents", "strokes", "gesture class"
  // What each analyst placed: times (seconds on the take's clock; a stroke's with its side,
  // "1.234 left") or the class.
  std::vector<std::string> first, second;
};

struct Agreement {
  std::string first, second;  // the analysts
  double tolerance_s = 0.050;
  TierAgreement accents, strokes;
  ClassAgreement classes;
  std::vector<Disagreement> disagreements;  // in the session's order of takes and phrases
};

// Throws swh::Error: not_found (session), invalid_argument (an analyst named twice).
Agreement review_agreement(store::Store& store, const std::string& session,
                           const std::string& first, const std::string& second,
                           double tolerance_s = 0.050);

// What `swh review agreement --json` prints and the studio's overview shows: {analysts,
// tolerance_ms, accents{phrases, agreed, share}, strokes{...}, classes{phrases, agreed, kappa},
// disagreements[{take, phrase, tier, first, second}]}.
void to_json(nlohmann::json& json, const Agreement& agreement);

}  // namespace swh::review
