// Analysts' changes from edited files, described and stored.
#include "review/review_changes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "core/text.hpp"
#include "prosody/gestures.hpp"
#include "swh/error.hpp"

namespace swh::review {
namespace {

std::string score_text(double score) {
  char text[16];
  std::snprintf(text, sizeof text, "%.2f", score);
  return text;
}

// The score of a proposal item, from the latest run's proposals.
std::map<std::int64_t, const store::AnnotationState*> by_proposal(
    const std::vector<store::AnnotationState>& items) {
  std::map<std::int64_t, const store::AnnotationState*> out;
  for (const store::AnnotationState& s : items)
    if (s.item.proposal_id) out[s.item.proposal_id] = &s;
  return out;
}

int phrase_at(const TakeAnalysis& a, double t) {
  for (const store::AlignedPhraseRecord& p : a.phrases)
    if (t >= p.start_s && t <= p.end_s) return p.position;
  return -1;
}

struct Header {
  std::string session, take, alignment;
  std::map<std::string, int> versions;  // "p12" -> 0
};

}  // namespace

std::string review_header(const TakeAnalysis& a, const std::vector<store::AnnotationState>& items,
                          const std::string& session) {
  std::string text = "swh review | session " + session + " | take " + a.take.name + " v" +
                     std::to_string(a.take.version) + " | alignment " +
                     std::to_string(a.alignment->id) + " | items";
  for (const store::AnnotationState& s : items) text += " " + item_key(s);
  return text;
}

namespace {

Header parse_header(const std::string& text) {
  Header h;
  std::istringstream in(text);
  std::string word, mode;
  while (in >> word) {
    if (word == "|") {
      mode.clear();
    } else if (mode.empty() &&
               (word == "session" || word == "take" || word == "alignment" || word == "items")) {
      mode = word;
    } else if (mode == "session" && h.session.empty()) {
      h.session = word;
    } else if (mode == "take" && h.take.empty()) {
      h.take = word;
    } else if (mode == "alignment" && h.alignment.empty()) {
      h.alignment = word;
    } else if (mode == "items") {
      ItemKey key;
      if (parse_item_key("#" + word, key)) {
        h.versions[std::string(key.proposal ? "p" : "i") + std::to_string(key.id)] = key.version;
      }
    }
  }
  return h;
}

// The words of a label without its key and its first word (the state).
std::string label_text(const std::string& label) {
  std::string text = label.substr(0, std::min(label.size(), label.rfind('#')));
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

std::string first_word(const std::string& text) {
  std::istringstream in(text);
  std::string w;
  in >> w;
  return w;
}

// What an item's state says of it: rejected, accepted (confirmed, moved, added, classified) or
// as proposed.
enum class Standing { proposed, accepted, rejected };
Standing standing(std::optional<store::AnnotationAction> action) {
  if (!action) return Standing::proposed;
  return *action == store::AnnotationAction::rejected ? Standing::rejected : Standing::accepted;
}

// Whether the item already stands as the change would leave it: the same edit imported again.
bool already_stands(const PlannedChange& c, const store::AnnotationState& now, double unmoved_s) {
  if (c.kind == store::AnnotationKind::gesture_class) return now.label == c.label;
  if (standing(c.action) != standing(now.state)) return false;
  if (c.action == store::AnnotationAction::rejected) return true;
  const bool span = c.kind == store::AnnotationKind::phase || c.kind == store::AnnotationKind::note;
  return std::abs(now.time_s - c.time_s) <= unmoved_s &&
         (!span || (std::abs(now.end_s - c.end_s) <= unmoved_s && now.label == c.label));
}

// A point an analyst added that an import of this file already stored.
bool already_added(const PlannedChange& c, const std::vector<store::AnnotationState>& items,
                   double unmoved_s) {
  return std::any_of(items.begin(), items.end(), [&](const store::AnnotationState& s) {
    return s.item.proposal_id == 0 && s.item.kind == c.kind && s.item.side == c.side &&
           s.label == c.label && standing(s.state) == Standing::accepted &&
           std::abs(s.time_s - c.time_s) <= unmoved_s && std::abs(s.end_s - c.end_s) <= unmoved_s;
  });
}

// Every change made to the item after `version` came from importing the same file (stored as
// `own_source`): the analyst's own earlier saves, not someone else's edits.
bool changed_since_only_from(store::Catalog& catalog, std::int64_t item, int version,
                             const std::string& own_source) {
  for (const store::AnnotationChangeRecord& r : catalog.annotations().changes(item))
    if (r.version > version && r.source != own_source) return false;
  return true;
}

// A tier of spans that carry no keys (each hand's gesture phases, the notes) against the items
// of `kind` and `side` as the file was exported with them. A span is first matched with an item
// of its label at its place (unchanged); then, for notes, with one at its place whose text
// changed (noted); then with one of its label it overlaps (moved or resized). Items left were
// deleted (rejected); spans left were added.
template <typename AsExported>
void span_changes(store::AnnotationKind kind, const std::string& side,
                  const std::vector<ReviewMarks::Span>& spans,
                  const std::vector<store::AnnotationState>& items, const AsExported& as_exported,
                  const TakeAnalysis& a, double unmoved_s, std::vector<PlannedChange>& out) {
  std::vector<store::AnnotationState> exported;
  for (const store::AnnotationState& s : items) {
    if (s.item.kind != kind || s.item.side != side) continue;
    if (std::optional<store::AnnotationState> was = as_exported(s);
        was && was->state != store::AnnotationAction::rejected)
      exported.push_back(*was);
  }
  std::vector<bool> item_matched(exported.size(), false), span_matched(spans.size(), false);
  auto same_place = [&](const ReviewMarks::Span& span, const store::AnnotationState& was) {
    return std::abs(span.start_s - was.time_s) <= unmoved_s &&
           std::abs(span.end_s - was.end_s) <= unmoved_s;
  };
  auto change = [&](const store::AnnotationState& was, store::AnnotationAction action,
                    const ReviewMarks::Span& span) {
    PlannedChange c = change_of(was, action);
    c.item_id = was.item.proposal_id ? 0 : was.item.id;
    c.kind = kind;
    c.side = side;
    c.time_s = span.start_s;
    c.end_s = span.end_s;
    c.label = span.label;
    out.push_back(c);
  };
  // Pairs each span left with the first item left that `matches` it, as `action` (none: as
  // it was).
  auto pair_up = [&](const auto& matches, std::optional<store::AnnotationAction> action) {
    for (std::size_t i = 0; i < spans.size(); ++i) {
      for (std::size_t k = 0; k < exported.size() && !span_matched[i]; ++k) {
        if (item_matched[k] || !matches(spans[i], exported[k])) continue;
        span_matched[i] = item_matched[k] = true;
        if (action) change(exported[k], *action, spans[i]);
      }
    }
  };
  pair_up([&](const auto& s, const auto& w) { return s.label == w.label && same_place(s, w); },
          std::nullopt);
  if (kind == store::AnnotationKind::note)
    pair_up([&](const auto& s, const auto& w) { return same_place(s, w); },
            store::AnnotationAction::noted);
  pair_up(
      [&](const auto& s, const auto& w) {
        return s.label == w.label && s.start_s < w.end_s && w.time_s < s.end_s;
      },
      store::AnnotationAction::moved);
  for (std::size_t k = 0; k < exported.size(); ++k) {
    if (item_matched[k]) continue;
    ReviewMarks::Span where{exported[k].time_s, exported[k].end_s, exported[k].label};
    change(exported[k], store::AnnotationAction::rejected, where);
  }
  for (std::size_t i = 0; i < spans.size(); ++i) {
    if (span_matched[i]) continue;
    PlannedChange c;
    c.kind = kind;
    c.side = side;
    c.phrase = phrase_at(a, 0.5 * (spans[i].start_s + spans[i].end_s));
    c.action = kind == store::AnnotationKind::note ? store::AnnotationAction::noted
                                                   : store::AnnotationAction::added;
    c.time_s = spans[i].start_s;
    c.end_s = spans[i].end_s;
    c.label = spans[i].label;
    out.push_back(c);
  }
}

// The changes a file makes against the catalog as it now stands: those whose result already
// stands are dropped (importing the same file twice is no change), and those to an item that
// only earlier imports of this same file changed since the export are based on its latest
// version (a later save of the file is no conflict with the earlier ones).
std::vector<PlannedChange> against_latest(store::Catalog& catalog,
                                          const std::vector<store::AnnotationState>& items,
                                          std::vector<PlannedChange> planned,
                                          const std::string& own_source, double unmoved_s) {
  std::vector<PlannedChange> out;
  for (PlannedChange& c : planned) {
    const store::AnnotationState* now = nullptr;
    for (const store::AnnotationState& s : items) {
      if ((c.proposal_id != 0 && s.item.proposal_id == c.proposal_id) ||
          (c.proposal_id == 0 && c.item_id != 0 && s.item.id == c.item_id))
        now = &s;
    }
    if (!now) {
      if (c.proposal_id == 0 && c.item_id == 0 && already_added(c, items, unmoved_s)) continue;
      out.push_back(std::move(c));
      continue;
    }
    if (already_stands(c, *now, unmoved_s)) continue;
    if (now->version > c.base_version && now->item.id != 0 &&
        changed_since_only_from(catalog, now->item.id, c.base_version, own_source))
      c.base_version = now->version;
    out.push_back(std::move(c));
  }
  return out;
}

Error beyond_recognition(const std::string& source, const std::string& format,
                         const std::string& what) {
  return Error(Errc::conflict, "the " + format + " was edited beyond recognition: " + what,
               ErrorPosition::of(source),
               "edit only the points, their labels and the gesture classes; export the take "
               "again (`swh review export`) and redo the edits there");
}

}  // namespace

std::string state_of_word(std::string word) {
  word = ascii_lowercase(word);
  for (const char* w : {"confirmed", "confirm", "ok", "yes", "y"})
    if (word == w) return "confirmed";
  for (const char* w : {"rejected", "reject", "no", "n", "x"})
    if (word == w) return "rejected";
  if (word == "proposed" || word == "moved" || word == "added") return word;
  return "";
}

std::optional<GestureClass> gesture_class_of(std::string text) {
  text = ascii_lowercase(first_word(text));
  if (text == "desc" || text == "d") return GestureClass::descriptive;
  if (text == "expr" || text == "e") return GestureClass::expressive;
  return kGestureClassNames.find(text);
}

std::string describe(const PlannedChange& c) {
  std::string what(store::kAnnotationKindNames[c.kind]);
  for (char& ch : what)
    if (ch == '_') ch = ' ';
  std::string name = c.proposal_id ? "#p" + std::to_string(c.proposal_id)
                                   : (c.item_id ? "#i" + std::to_string(c.item_id) : "(new)");
  char times[96];
  if (c.action == store::AnnotationAction::moved) {
    std::snprintf(times, sizeof times, " %.3f s -> %.3f s", c.from_s, c.time_s);
  } else if (c.end_s > c.time_s) {
    std::snprintf(times, sizeof times, " %.3f-%.3f s", c.time_s, c.end_s);
  } else {
    std::snprintf(times, sizeof times, " at %.3f s", c.time_s);
  }
  std::string out = std::string(store::kAnnotationActionNames[c.action]) + " " + what + " " + name;
  if (c.phrase >= 0) out += " (phrase " + std::to_string(c.phrase) + ")";
  if (!c.side.empty()) out += " " + c.side;
  out += times;
  if (!c.label.empty()) out += " \"" + c.label + "\"";
  return out;
}

std::string import_source(std::string_view format, const std::string& path) {
  std::error_code unresolved;
  const std::filesystem::path absolute = std::filesystem::weakly_canonical(path, unresolved);
  return std::string(format) + " " + (unresolved ? path : absolute.string());
}

AppliedChanges apply_changes(store::Catalog& catalog, const store::TakeRecord& take,
                             const std::vector<PlannedChange>& changes, const std::string& analyst,
                             const std::string& source) {
  if (analyst.empty()) {
    throw Error(Errc::invalid_argument, "a change needs the analyst who made it", {},
                "give --analyst NAME");
  }
  AppliedChanges done;
  sqlite::Transaction change(catalog.database());
  for (const PlannedChange& c : changes) {
    std::int64_t item = c.item_id;
    if (c.proposal_id != 0) {
      item = catalog.annotations().item_of_proposal(c.proposal_id);
    } else if (item == 0) {
      item = catalog.annotations().add_item({0, take.id, 0, c.kind, c.phrase, c.side, ""});
    } else if (std::optional<store::AnnotationItemRecord> found = catalog.annotations().item(item);
               !found || found->take_id != take.id) {
      throw Error(Errc::not_found,
                  "take " + take.name + " has no annotation item " + std::to_string(item), {},
                  "export the take again and edit that file");
    }
    store::AnnotationChangeRecord record;
    record.item_id = item;
    record.base_version = c.base_version;
    record.analyst = analyst;
    record.action = c.action;
    record.time_s = c.time_s;
    record.end_s = c.end_s;
    record.label = c.label;
    record.source = source;
    done.conflicts += catalog.annotations().add_change(record).conflict;
    ++done.changes;
    done.items.push_back(item);
  }
  change.commit();
  return done;
}

std::string point_label(const store::AnnotationState& s) {
  std::string label(store::state_name(s.state));
  if (s.item.proposal_id != 0) label += " " + score_text(s.score) + " r" + std::to_string(s.rank);
  label += " " + (s.item.kind == store::AnnotationKind::stroke ? s.item.side : s.label);
  while (label.back() == ' ') label.pop_back();
  return label + " #" + item_key(s);
}

PlannedChange change_of(const store::AnnotationState& s, store::AnnotationAction action) {
  PlannedChange c;
  c.proposal_id = s.item.proposal_id;
  c.item_id = s.item.id;
  c.kind = s.item.kind;
  c.phrase = s.item.phrase;
  c.side = s.item.side;
  c.base_version = s.version;
  c.action = action;
  c.from_s = s.time_s;
  c.time_s = s.time_s;
  c.end_s = s.end_s;
  c.label = s.label;
  return c;
}

std::string item_key(const store::AnnotationState& s) {
  return s.item.proposal_id != 0
             ? "p" + std::to_string(s.item.proposal_id) + "." + std::to_string(s.version)
             : "i" + std::to_string(s.item.id) + "." + std::to_string(s.version);
}

bool parse_item_key(const std::string& label, ItemKey& key) {
  const std::size_t hash = label.rfind('#');
  if (hash == std::string::npos || hash + 2 >= label.size()) return false;
  const char kind = label[hash + 1];
  if (kind != 'p' && kind != 'i') return false;
  const char* start = label.c_str() + hash + 2;
  char* end = nullptr;
  const long long id = std::strtoll(start, &end, 10);
  if (end == start || *end != '.' || id <= 0) return false;
  const char* version_start = end + 1;
  const long version = std::strtol(version_start, &end, 10);
  if (end == version_start || version < 0) return false;
  for (; *end; ++end)
    if (*end != ' ' && *end != '\t') return false;  // the key ends the label
  key = {kind == 'p', static_cast<std::int64_t>(id), static_cast<int>(version)};
  return true;
}

std::vector<PlannedChange> marks_changes(store::Catalog& catalog, const TakeAnalysis& a,
                                         const std::string& session, const ReviewMarks& marks,
                                         const std::string& source) {
  const std::vector<store::AnnotationState> items = catalog.annotations().of_take(a.take.id);
  const std::string& format = marks.format;
  if (marks.header.find("swh review") == std::string::npos) {
    throw Error(Errc::conflict, "the " + format + " names no swh take: it was not exported by swh",
                ErrorPosition::of(source), "export the take with `swh review export`");
  }
  const Header header = parse_header(marks.header);
  if (header.session != session || header.take != a.take.name) {
    throw Error(Errc::conflict,
                "the " + format + " is of take " + header.take + " of session " + header.session +
                    ", not of " + a.take.name + " of " + session,
                ErrorPosition::of(source), "import it to the take it was exported from");
  }
  if (!a.alignment || header.alignment != std::to_string(a.alignment->id)) {
    throw Error(Errc::conflict,
                "take " + a.take.name + " was aligned again since the " + format + " was exported",
                ErrorPosition::of(source),
                "export the take again (`swh review export`) and redo the edits there");
  }
  if (marks.end_s && std::abs(*marks.end_s - a.duration_s()) > 0.05) {
    throw beyond_recognition(source, format,
                             "it ends at " + score_text(*marks.end_s) + " s, the take at " +
                                 score_text(a.duration_s()) + " s");
  }
  const std::vector<std::string>& said = marks.words;
  if (said.size() != a.words.size()) {
    throw beyond_recognition(source, format,
                             "its words tier holds " + std::to_string(said.size()) +
                                 " words, the take's alignment " + std::to_string(a.words.size()));
  }
  for (std::size_t w = 0; w < said.size(); ++w) {
    if (said[w] != a.words[w].display) {
      throw beyond_recognition(source, format,
                               "word " + std::to_string(w + 1) + " is \"" + said[w] +
                                   "\" where the take says \"" + a.words[w].display + "\"");
    }
  }

  std::vector<PlannedChange> out;
  const std::map<std::int64_t, const store::AnnotationState*> proposals = by_proposal(items);
  std::map<std::int64_t, const store::AnnotationState*> added;
  for (const store::AnnotationState& s : items)
    if (!s.item.proposal_id) added[s.item.id] = &s;
  auto exported_version = [&](const store::AnnotationState& s) {
    auto v = header.versions.find(s.item.proposal_id ? "p" + std::to_string(s.item.proposal_id)
                                                     : "i" + std::to_string(s.item.id));
    return v == header.versions.end() ? -1 : v->second;
  };
  // An item as the file was exported with it.
  auto as_exported = [&](const store::AnnotationState& now, int version) {
    std::optional<store::AnnotationState> then;
    if (version == now.version) {
      then = now;
    } else if (now.item.id != 0) {
      then = catalog.annotations().state_at(now.item.id, version);
    }
    if (!then) {
      throw beyond_recognition(source, format,
                               "it names version " + std::to_string(version) + " of #" +
                                   item_key(now) + ", which the item never had");
    }
    return *then;
  };

  for (const char* tier_name : {kTierAccents, kTierStrokes}) {
    const store::AnnotationKind kind = tier_name == std::string(kTierAccents)
                                           ? store::AnnotationKind::pitch_accent
                                           : store::AnnotationKind::stroke;
    const std::optional<std::vector<ReviewMarks::Point>>& tier =
        kind == store::AnnotationKind::pitch_accent ? marks.accents : marks.strokes;
    if (!tier)
      throw beyond_recognition(source, format,
                               std::string("its tier \"") + tier_name + "\" is gone");
    std::map<std::string, bool> present;
    for (const ReviewMarks::Point& point : *tier) {
      ItemKey key;
      const std::string text = label_text(point.label);
      if (!parse_item_key(point.label, key)) {
        // A point the analyst added.
        PlannedChange c;
        c.kind = kind;
        c.action = store::AnnotationAction::added;
        c.phrase = phrase_at(a, point.time_s);
        c.time_s = c.end_s = point.time_s;
        std::string rest = text;
        const std::string state = state_of_word(first_word(rest));
        if (!state.empty()) rest = rest.substr(std::min(rest.size(), first_word(rest).size() + 1));
        if (kind == store::AnnotationKind::stroke) {
          const std::string side = ascii_lowercase(first_word(rest));
          if (side == "left" || side == "right") c.side = side;
        }
        c.label = rest;
        out.push_back(c);
        continue;
      }
      const store::AnnotationState* now = nullptr;
      if (key.proposal) {
        auto f = proposals.find(key.id);
        if (f != proposals.end()) now = f->second;
      } else {
        auto f = added.find(key.id);
        if (f != added.end()) now = f->second;
      }
      if (!now || now->item.kind != kind) {
        throw beyond_recognition(
            source, format,
            std::string("the point \"") + point.label + "\" in \"" + tier_name + "\" names no " +
                std::string(store::kAnnotationKindNames[kind]) + " of this take");
      }
      present[item_key(*now).substr(0, item_key(*now).find('.'))] = true;
      const store::AnnotationState exported = as_exported(*now, key.version);
      const store::AnnotationState* was = &exported;
      std::string state = state_of_word(first_word(text));
      if (state.empty()) {
        throw Error(Errc::invalid_argument,
                    "the point at " + score_text(point.time_s) + " s in \"" + tier_name +
                        "\" says \"" + first_word(text) + "\"",
                    ErrorPosition::of(source),
                    "begin its label with confirmed (ok) or rejected (x), or leave proposed");
      }
      const bool moved = std::abs(point.time_s - was->time_s) > marks.unmoved_s;
      PlannedChange c;
      c.proposal_id = was->item.proposal_id;
      c.item_id = was->item.proposal_id ? 0 : was->item.id;
      c.kind = kind;
      c.phrase = was->item.phrase;
      c.side = was->item.side;
      c.base_version = key.version;
      c.from_s = was->time_s;
      c.time_s = c.end_s = point.time_s;
      c.label = was->item.proposal_id ? "" : was->label;
      if (state == "rejected" && was->state != store::AnnotationAction::rejected) {
        c.action = store::AnnotationAction::rejected;
      } else if (moved && state != "rejected") {
        c.action = store::AnnotationAction::moved;
      } else if (state == "confirmed" && was->state != store::AnnotationAction::confirmed) {
        c.action = store::AnnotationAction::confirmed;
      } else {
        continue;  // as it was
      }
      out.push_back(c);
    }
    // A point deleted: rejected.
    for (const store::AnnotationState& s : items) {
      if (s.item.kind != kind) continue;
      const std::string k = item_key(s);
      if (present.count(k.substr(0, k.find('.')))) continue;
      const int version = exported_version(s);
      if (version < 0) continue;  // made after the export: not in this file
      const store::AnnotationState was = as_exported(s, version);
      if (was.state == store::AnnotationAction::rejected) continue;
      PlannedChange c;
      c.proposal_id = s.item.proposal_id;
      c.item_id = s.item.proposal_id ? 0 : s.item.id;
      c.kind = kind;
      c.phrase = s.item.phrase;
      c.side = s.item.side;
      c.base_version = version;
      c.action = store::AnnotationAction::rejected;
      c.from_s = c.time_s = c.end_s = was.time_s;
      c.label = s.item.proposal_id ? "" : was.label;
      out.push_back(c);
    }
  }

  if (!marks.classes)
    throw beyond_recognition(source, format, "its tier \"gesture class\" is gone");
  for (const ReviewMarks::Span& i : *marks.classes) {
    const int phrase = phrase_at(a, 0.5 * (i.start_s + i.end_s));
    // Gaps between phrases come back as empty intervals; only a phrase's own interval counts.
    const std::string typed = label_text(i.label);
    if (phrase < 0 || typed.empty()) continue;
    const std::optional<GestureClass> cls = gesture_class_of(typed);
    if (!cls) {
      throw Error(Errc::invalid_argument,
                  "the gesture class of phrase " + std::to_string(phrase) + " is \"" + typed + "\"",
                  ErrorPosition::of(source), "write descriptive (d) or expressive (e)");
    }
    const store::AnnotationState* now = nullptr;
    for (const store::AnnotationState& s : items)
      if (s.item.kind == store::AnnotationKind::gesture_class && s.item.phrase == phrase) now = &s;
    ItemKey key;
    const bool keyed =
        parse_item_key(i.label, key) && now && !key.proposal && key.id == now->item.id;
    const int version = keyed ? key.version : (now ? exported_version(*now) : -1);
    // Compared with the class the file was exported with (none, when it had none).
    std::string before;
    if (now && version > 0) before = as_exported(*now, version).label;
    if (before == kGestureClassNames[*cls]) continue;
    PlannedChange c;
    c.kind = store::AnnotationKind::gesture_class;
    c.phrase = phrase;
    c.action = store::AnnotationAction::classified;
    c.time_s = i.start_s;
    c.end_s = i.end_s;
    c.label = kGestureClassNames[*cls];
    if (now) {
      c.item_id = now->item.id;
      c.base_version = std::max(version, 0);
    }
    out.push_back(c);
  }
  // Phases and notes: an item as the file was exported with it, none when it is not in it.
  auto exported_state =
      [&](const store::AnnotationState& s) -> std::optional<store::AnnotationState> {
    const int version = exported_version(s);
    if (version < 0) return std::nullopt;
    return as_exported(s, version);
  };
  for (const auto& [tier, side] :
       {std::pair{&marks.phases_left, "left"}, std::pair{&marks.phases_right, "right"}}) {
    if (!*tier) continue;
    for (const ReviewMarks::Span& span : **tier) {
      if (std::find(prosody::kGesturePhaseNames.begin(), prosody::kGesturePhaseNames.end(),
                    span.label) == prosody::kGesturePhaseNames.end()) {
        throw Error(Errc::invalid_argument,
                    "the " + std::string(side) + " hand's gesture phase at " +
                        score_text(span.start_s) + " s is \"" + span.label + "\"",
                    ErrorPosition::of(source), "choose preparation, stroke, hold or retraction");
      }
    }
    span_changes(store::AnnotationKind::phase, side, **tier, items, exported_state, a,
                 marks.unmoved_s, out);
  }
  if (marks.notes) {
    std::vector<ReviewMarks::Span> notes = *marks.notes;
    std::erase_if(notes, [](const ReviewMarks::Span& n) { return n.label.empty(); });
    span_changes(store::AnnotationKind::note, "", notes, items, exported_state, a, marks.unmoved_s,
                 out);
  }
  return against_latest(catalog, items, std::move(out),
                        import_source(ascii_lowercase(marks.format), source), marks.unmoved_s);
}

}  // namespace swh::review
