// An analyst's decision from the browser, checked and stored.
#include "studio/decisions.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "studio/take_view.hpp"
#include "swh/error.hpp"
#include "swh/gesture_class.hpp"

namespace swh::studio {
namespace {

using store::AnnotationAction;
using store::AnnotationKind;

[[noreturn]] void refuse(const std::string& field, const std::string& what) {
  ErrorPosition where;
  where.source = "decision." + field;
  throw Error(Errc::invalid_argument, "the decision's " + field + " " + what, where,
              "reload the take's page");
}

const nlohmann::json& field(const nlohmann::json& body, const char* name) {
  static const nlohmann::json absent;
  const auto found = body.find(name);
  return found == body.end() ? absent : *found;
}

std::string text_field(const nlohmann::json& body, const char* name, std::size_t longest) {
  const nlohmann::json& value = field(body, name);
  if (value.is_null()) return {};
  if (!value.is_string()) refuse(name, "is not text");
  const std::string text = value.get<std::string>();
  if (text.size() > longest) refuse(name, "is longer than " + std::to_string(longest) + " bytes");
  for (unsigned char c : text)
    if (c < 0x20 || c == 0x7f) refuse(name, "holds a control character");
  return text;
}

double time_field(const nlohmann::json& body, const char* name, double duration_s) {
  const nlohmann::json& value = field(body, name);
  if (!value.is_number()) refuse(name, "is not a number of seconds");
  const double t = value.get<double>();
  // A point may sit on the take's last sample.
  if (!std::isfinite(t) || t < 0 || t > duration_s + 1e-6) {
    char text[96];
    std::snprintf(text, sizeof text, "%.4f s is outside the take (0 to %.4f s)", t, duration_s);
    refuse(name, text);
  }
  return t;
}

bool point_kind(AnnotationKind kind) {
  return kind == AnnotationKind::pitch_accent || kind == AnnotationKind::stroke ||
         kind == AnnotationKind::transition;
}

// What each kind of item can be changed by.
bool allowed(AnnotationKind kind, AnnotationAction action) {
  switch (action) {
    case AnnotationAction::confirmed:
    case AnnotationAction::moved:
    case AnnotationAction::rejected:
      return kind != AnnotationKind::gesture_class && kind != AnnotationKind::note;
    case AnnotationAction::classified:
      return kind == AnnotationKind::gesture_class;
    case AnnotationAction::noted:
      return kind == AnnotationKind::note;
    case AnnotationAction::added:
      return kind != AnnotationKind::gesture_class;
    case AnnotationAction::reverted:
      return false;  // made by the server from an undo, never asked for
  }
  return false;
}

// An undo of version `seen` of an item: a change that puts it back as it stood before — the
// decision before, or the proposal (reverted); an added point's first version undone removes
// it (rejected).
void undo(store::Catalog& catalog, const store::AnnotationState& state, int seen,
          review::PlannedChange& change) {
  if (seen < 1) refuse("version", "0 is the proposal itself: there is nothing to undo");
  const std::optional<store::AnnotationState> before =
      catalog.annotations().state_at(state.item.id, seen - 1);
  if (!before) {
    change.action = AnnotationAction::rejected;
    change.time_s = state.time_s;
    change.end_s = state.end_s;
    return;
  }
  change.action = before->state.value_or(AnnotationAction::reverted);
  change.time_s = before->time_s;
  change.end_s = before->end_s;
  change.label = before->label;
}

}  // namespace

review::PlannedChange parse_decision(store::Catalog& catalog, const store::TakeRecord& take,
                                     const nlohmann::json& body, std::string& analyst) {
  const std::optional<store::AlignmentRecord> alignment = catalog.alignments().latest(take.id);
  if (!alignment) {
    throw Error(Errc::conflict, "take " + take.name + " is not aligned", {},
                "`swh align --session` first");
  }
  const double duration_s = alignment->duration_s;
  const std::vector<store::AlignedPhraseRecord> phrases =
      catalog.alignments().phrases(alignment->id);
  if (!body.is_object()) refuse("body", "is not a JSON object");
  analyst = text_field(body, "analyst", 64);
  if (analyst.empty()) refuse("analyst", "is missing: name yourself first");
  review::PlannedChange change;
  const std::string action = text_field(body, "action", 32);
  const bool undoing = action == "undone";
  if (!undoing) {
    ErrorPosition where;
    where.source = "decision.action";
    change.action = store::kAnnotationActionNames.parse(action, where);
  }
  const std::string key = text_field(body, "key", 24);
  std::optional<store::AnnotationState> state;
  if (!key.empty()) {
    char* end = nullptr;
    const long long id = std::strtoll(key.c_str() + 1, &end, 10);
    if ((key[0] != 'p' && key[0] != 'i') || end == key.c_str() + 1 || *end != '\0' || id <= 0)
      refuse("key", "\"" + key + "\" names no item (p12, i7)");
    for (const store::AnnotationState& s : catalog.annotations().of_take(take.id))
      if (item_key(s) == key) state = s;
    if (!state) refuse("key", key + " is not an item of take " + take.name);
    change.proposal_id = state->item.proposal_id;
    change.item_id = state->item.id;
    change.kind = state->item.kind;
    change.phrase = state->item.phrase;
    change.side = state->item.side;
    change.from_s = state->time_s;
    const nlohmann::json& version = field(body, "version");
    if (!version.is_number_integer()) refuse("version", "is not the item's version seen");
    change.base_version = version.get<int>();
    if (change.base_version < 0 || change.base_version > state->version)
      refuse("version", std::to_string(change.base_version) + " is not one " + key +
                            " has had (it is at " + std::to_string(state->version) + ")");
    if (undoing) {
      if (state->item.id == 0) refuse("version", "0 is the proposal itself: nothing to undo");
      undo(catalog, *state, change.base_version, change);
      return change;
    }
  } else if (undoing) {
    refuse("key", "is missing: an undo names the item it takes back");
  } else {
    if (change.action != AnnotationAction::added && change.action != AnnotationAction::classified)
      refuse("key", "is missing: only a new point or class needs none");
    ErrorPosition where;
    where.source = "decision.kind";
    change.kind = store::kAnnotationKindNames.parse(text_field(body, "kind", 32), where);
    const nlohmann::json& phrase = field(body, "phrase");
    if (!phrase.is_number_integer()) refuse("phrase", "is not a phrase's number");
    change.phrase = phrase.get<int>();
    if (change.phrase < 0 || change.phrase >= static_cast<int>(phrases.size()))
      refuse("phrase", std::to_string(change.phrase) + " is not one of the take's " +
                           std::to_string(phrases.size()) + " phrases");
    change.side = text_field(body, "side", 8);
    if (change.side != "" && change.side != "left" && change.side != "right")
      refuse("side", "is not left or right");
    if (change.kind == AnnotationKind::stroke && change.side.empty())
      refuse("side", "is missing: a stroke is of a hand");
  }
  if (!allowed(change.kind, change.action))
    refuse("action", std::string(store::kAnnotationActionNames[change.action]) +
                         " cannot change a " +
                         std::string(store::kAnnotationKindNames[change.kind]));
  if (change.kind == AnnotationKind::gesture_class) {
    // A class spans its phrase; only its label is the analyst's.
    const std::string label = text_field(body, "label", 32);
    const std::optional<GestureClass> gesture_class = review::gesture_class_of(label);
    if (!gesture_class) refuse("label", "\"" + label + "\" is not a gesture class (d, e)");
    change.label = std::string(gesture_class_name(gesture_class));
    change.time_s = phrases[static_cast<std::size_t>(change.phrase)].start_s;
    change.end_s = phrases[static_cast<std::size_t>(change.phrase)].end_s;
    return change;
  }
  change.time_s = time_field(body, "time_s", duration_s);
  change.end_s = point_kind(change.kind) ? change.time_s : time_field(body, "end_s", duration_s);
  if (change.end_s < change.time_s) refuse("end_s", "is before time_s");
  change.label = text_field(body, "label", 200);
  return change;
}

nlohmann::json store_decision(store::Catalog& catalog, const store::TakeRecord& take,
                              const review::PlannedChange& change, const std::string& analyst) {
  const review::AppliedChanges stored =
      review::apply_changes(catalog, take, {change}, analyst, "studio");
  return item_json(*catalog.annotations().state(stored.items.front()));
}

}  // namespace swh::studio
