// Two analysts' decisions on a session, compared.
#include "review/agreement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include <nlohmann/json.hpp>

#include "store/session.hpp"
#include "swh/error.hpp"

namespace swh::review {
namespace {

struct Placed {
  double time_s = 0;
  std::string side;  // a stroke's hand
};

// One analyst's decisions in one phrase.
struct PhraseDecisions {
  bool accents_decided = false, strokes_decided = false;
  std::vector<Placed> accents, strokes;
  std::string gesture_class;
};

using Decisions = std::map<int, PhraseDecisions>;  // by phrase

bool places(store::AnnotationAction action) {
  return action == store::AnnotationAction::confirmed || action == store::AnnotationAction::moved ||
         action == store::AnnotationAction::added;
}

// A decision of an analyst's, in the phrase of the item it was made on.
void record(PhraseDecisions& d, const store::AnnotationState& s,
            const store::AnnotationChangeRecord& latest) {
  switch (s.item.kind) {
    case store::AnnotationKind::pitch_accent:
      d.accents_decided = true;
      if (places(latest.action)) d.accents.push_back({latest.time_s, ""});
      break;
    case store::AnnotationKind::stroke:
      d.strokes_decided = true;
      if (places(latest.action)) d.strokes.push_back({latest.time_s, s.item.side});
      break;
    case store::AnnotationKind::gesture_class:
      if (!latest.label.empty()) d.gesture_class = latest.label;
      break;
    default:
      break;
  }
}

// What each of the two analysts last did to each item of a take, each item's history read once.
std::pair<Decisions, Decisions> decisions_of(store::Catalog& catalog,
                                             const std::vector<store::AnnotationState>& items,
                                             const std::string& first, const std::string& second) {
  std::pair<Decisions, Decisions> out;
  for (const store::AnnotationState& s : items) {
    if (s.item.id == 0 || s.item.phrase < 0) continue;
    const std::vector<store::AnnotationChangeRecord> changes =
        catalog.annotations().changes(s.item.id);
    for (auto [analyst, decisions] : {std::pair{&first, &out.first}, {&second, &out.second}}) {
      const auto latest = std::find_if(changes.rbegin(), changes.rend(),
                                       [&](const auto& c) { return c.analyst == *analyst; });
      if (latest != changes.rend()) record((*decisions)[s.item.phrase], s, *latest);
    }
  }
  return out;
}

// The same points, one for one, each within `tolerance_s` of its partner on the same hand.
bool same_points(std::vector<Placed> a, std::vector<Placed> b, double tolerance_s) {
  if (a.size() != b.size()) return false;
  const auto order = [](const Placed& x, const Placed& y) {
    return std::tie(x.side, x.time_s) < std::tie(y.side, y.time_s);
  };
  std::sort(a.begin(), a.end(), order);
  std::sort(b.begin(), b.end(), order);
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].side != b[i].side || std::fabs(a[i].time_s - b[i].time_s) > tolerance_s) return false;
  return true;
}

std::vector<std::string> described(const std::vector<Placed>& points) {
  std::vector<std::string> out;
  char text[64];
  for (const Placed& p : points) {
    std::snprintf(text, sizeof text, "%.3f%s%s", p.time_s, p.side.empty() ? "" : " ",
                  p.side.c_str());
    out.push_back(text);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

Agreement review_agreement(store::Store& store, const std::string& session_name,
                           const std::string& first, const std::string& second,
                           double tolerance_s) {
  if (first == second) {
    throw Error(Errc::invalid_argument, "agreement needs two analysts, not " + first + " twice", {},
                "name two analysts: --analysts ana,ben");
  }
  store::Catalog& catalog = store.catalog();
  const store::SessionRecord session = store::require_session(store, session_name);
  Agreement out;
  out.first = first;
  out.second = second;
  out.tolerance_s = tolerance_s;
  std::map<std::string, std::size_t> first_classes, second_classes;
  for (const store::TakeRecord& take : catalog.takes().latest_versions(session.id)) {
    const auto [a, b] =
        decisions_of(catalog, catalog.annotations().of_take(take.id), first, second);
    for (const auto& [phrase, mine] : a) {
      const auto theirs_at = b.find(phrase);
      if (theirs_at == b.end()) continue;
      const PhraseDecisions& theirs = theirs_at->second;
      auto compare = [&](bool decided, const std::vector<Placed>& x, const std::vector<Placed>& y,
                         TierAgreement& tier, const char* name) {
        if (!decided) return;
        ++tier.phrases;
        if (same_points(x, y, tolerance_s)) {
          ++tier.agreed;
        } else {
          out.disagreements.push_back({take.name, phrase, name, described(x), described(y)});
        }
      };
      compare(mine.accents_decided && theirs.accents_decided, mine.accents, theirs.accents,
              out.accents, "pitch accents");
      compare(mine.strokes_decided && theirs.strokes_decided, mine.strokes, theirs.strokes,
              out.strokes, "strokes");
      if (!mine.gesture_class.empty() && !theirs.gesture_class.empty()) {
        ++out.classes.phrases;
        ++first_classes[mine.gesture_class];
        ++second_classes[theirs.gesture_class];
        if (mine.gesture_class == theirs.gesture_class) {
          ++out.classes.agreed;
        } else {
          out.disagreements.push_back(
              {take.name, phrase, "gesture class", {mine.gesture_class}, {theirs.gesture_class}});
        }
      }
    }
  }
  if (out.classes.phrases > 0) {
    const auto n = static_cast<double>(out.classes.phrases);
    const double observed = static_cast<double>(out.classes.agreed) / n;
    double chance = 0;
    for (const auto& [label, count] : first_classes) {
      const auto other = second_classes.find(label);
      if (other != second_classes.end())
        chance += static_cast<double>(count) / n * static_cast<double>(other->second) / n;
    }
    out.classes.kappa = chance < 1 ? (observed - chance) / (1 - chance) : 1;
  }
  return out;
}

void to_json(nlohmann::json& json, const Agreement& a) {
  auto tier = [](const TierAgreement& t) {
    return nlohmann::json{{"phrases", t.phrases}, {"agreed", t.agreed}, {"share", t.share()}};
  };
  nlohmann::json listed = nlohmann::json::array();
  for (const Disagreement& d : a.disagreements)
    listed.push_back({{"take", d.take},
                      {"phrase", d.phrase},
                      {"tier", d.tier},
                      {"first", d.first},
                      {"second", d.second}});
  json = {
      {"analysts", {a.first, a.second}},
      {"tolerance_ms", a.tolerance_s * 1000},
      {"accents", tier(a.accents)},
      {"strokes", tier(a.strokes)},
      {"classes",
       {{"phrases", a.classes.phrases}, {"agreed", a.classes.agreed}, {"kappa", a.classes.kappa}}},
      {"disagreements", listed}};
}

}  // namespace swh::review
