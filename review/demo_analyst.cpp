// The automatic stand-in for analysts.
#include "review/demo_analyst.hpp"

#include <map>
#include <set>

#include "ingest/session.hpp"
#include "review/review_changes.hpp"
#include "review/truth_score.hpp"

namespace swh::review {
namespace {

PlannedChange confirm(const db::AnnotationState& s) {
  PlannedChange c;
  c.proposal_id = s.item.proposal_id;
  c.item_id = s.item.id;
  c.kind = s.item.kind;
  c.phrase = s.item.phrase;
  c.side = s.item.side;
  c.base_version = s.version;
  c.action = "confirmed";
  c.time_s = s.time_s;
  c.end_s = s.end_s;
  c.label = s.label;
  return c;
}

}  // namespace

AutomaticReview confirm_automatically(ingest::Store& store, const std::string& session_name,
                                      const std::string& simulated_folder) {
  db::Catalog& catalog = store.catalog();
  const db::SessionRecord session = ingest::require_session(store, session_name);
  AutomaticReview done;
  for (const db::TakeRecord& take : catalog.latest_takes(session.id)) {
    const std::optional<db::ProposalRunRecord> run = catalog.latest_proposal_run(take.id);
    if (!run) continue;
    ++done.takes;
    std::map<std::int64_t, int> gesture_of;  // proposal id -> gesture
    for (const db::ProposalRecord& p : catalog.proposals(run->id)) gesture_of[p.id] = p.gesture;
    const std::vector<db::AnnotationState> states = catalog.annotations(take.id);

    // What a person already decided, per kind and phrase, is theirs.
    std::set<std::pair<std::string, int>> decided;
    for (const db::AnnotationState& s : states)
      if (s.state != "proposed") decided.insert({s.item.kind, s.item.phrase});
    std::map<std::pair<std::string, int>, const db::AnnotationState*> best;
    for (const db::AnnotationState& s : states) {
      if (s.state != "proposed" || s.item.phrase < 0 || decided.count({s.item.kind, s.item.phrase}))
        continue;
      if (s.item.kind != "pitch_accent" && s.item.kind != "stroke") continue;
      const db::AnnotationState*& b = best[{s.item.kind, s.item.phrase}];
      if (!b || s.rank < b->rank) b = &s;
    }
    std::vector<PlannedChange> changes;
    std::set<int> confirmed_gestures;
    for (const auto& [key, s] : best) {
      changes.push_back(confirm(*s));
      if (key.first == "pitch_accent") {
        ++done.accents;
      } else {
        ++done.strokes;
        confirmed_gestures.insert(gesture_of[s->item.proposal_id]);
      }
    }
    for (const db::AnnotationState& s : states) {
      if (s.state != "proposed" || decided.count({s.item.kind, s.item.phrase})) continue;
      if (s.item.kind == "phase" && confirmed_gestures.count(gesture_of[s.item.proposal_id])) {
        changes.push_back(confirm(s));
        ++done.phases;
      } else if (s.item.kind == "transition") {
        changes.push_back(confirm(s));
        ++done.transitions;
      }
    }
    if (!simulated_folder.empty()) {
      const std::vector<db::AlignedPhraseRecord> phrases =
          catalog.aligned_phrases(run->alignment_id);
      for (const auto& [phrase, kind] :
           truth_gesture_classes(truth_file_for(simulated_folder, take.name))) {
        if (phrase < 0 || static_cast<std::size_t>(phrase) >= phrases.size() ||
            decided.count({"gesture_class", phrase}))
          continue;
        PlannedChange c;
        c.kind = "gesture_class";
        c.phrase = phrase;
        c.action = "classified";
        c.time_s = phrases[static_cast<std::size_t>(phrase)].start_s;
        c.end_s = phrases[static_cast<std::size_t>(phrase)].end_s;
        c.label = kind;
        changes.push_back(c);
        ++done.classes;
      }
    }
    if (!changes.empty()) apply_changes(catalog, take, changes, kDemoAnalyst, "automatic");
  }
  return done;
}

}  // namespace swh::review
