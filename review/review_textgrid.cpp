// Takes out to Praat TextGrids and analysts' edits back in.
#include "review/review_textgrid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "align/textgrid.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace swh::review {
namespace {

// Praat writes times with enough digits; a point an analyst did not touch comes back within
// this.
constexpr double kUnmoved_s = 0.0005;

double take_duration(const TakeAnalysis& a) {
  return static_cast<double>(a.speech.size()) / std::max(1, a.sample_rate);
}

std::string score_text(double score) {
  char text[16];
  std::snprintf(text, sizeof text, "%.2f", score);
  return text;
}

// The score of a proposal item, from the latest run's proposals.
std::map<std::int64_t, const db::AnnotationState*> by_proposal(
    const std::vector<db::AnnotationState>& items) {
  std::map<std::int64_t, const db::AnnotationState*> out;
  for (const db::AnnotationState& s : items)
    if (s.item.proposal_id) out[s.item.proposal_id] = &s;
  return out;
}

int phrase_at(const TakeAnalysis& a, double t) {
  for (const db::AlignedPhraseRecord& p : a.phrases)
    if (t >= p.start_s && t <= p.end_s) return p.position;
  return -1;
}

struct Header {
  std::string session, take, alignment;
  std::map<std::string, int> versions;  // "p12" -> 0
};

std::string header_text(const TakeAnalysis& a, const std::vector<db::AnnotationState>& items,
                        const std::string& session) {
  std::string text = "swh review | session " + session + " | take " + a.take.name + " v" +
                     std::to_string(a.take.version) + " | alignment " +
                     std::to_string(a.alignment->id) + " | items";
  for (const db::AnnotationState& s : items) text += " " + item_key(s);
  return text;
}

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

Error beyond_recognition(const std::string& source, const std::string& what) {
  return Error(Errc::conflict, "the TextGrid was edited beyond recognition: " + what,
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

std::string gesture_class_of(std::string text) {
  text = ascii_lowercase(first_word(text));
  if (text == "descriptive" || text == "desc" || text == "d") return "descriptive";
  if (text == "expressive" || text == "expr" || text == "e") return "expressive";
  return "";
}

std::string review_textgrid(const TakeAnalysis& a, const std::vector<db::AnnotationState>& items,
                            const std::string& session) {
  if (!a.alignment || a.phrases.empty()) {
    ErrorPosition where;
    where.source = a.take.name;
    throw Error(Errc::invalid_argument, "take " + a.take.name + " is not aligned to its line",
                where, "`swh align --session " + session + "` first");
  }
  align::TextGrid grid;
  grid.end_s = take_duration(a);
  grid.tiers.push_back({kTierSwh, false, {{0, grid.end_s, header_text(a, items, session)}}, {}});
  align::TextGridTier phrases{kTierPhrases, false, {}, {}}, words{kTierWords, false, {}, {}},
      phones{kTierPhones, false, {}, {}};
  for (const db::AlignedPhraseRecord& p : a.phrases)
    phrases.intervals.push_back({p.start_s, p.end_s, p.text + " [" + p.edge_id + "]"});
  for (const db::AlignedWordRecord& w : a.words)
    words.intervals.push_back({w.start_s, w.end_s, w.display});
  for (const db::AlignedPhoneRecord& p : a.phones)
    phones.intervals.push_back({p.start_s, p.end_s, p.phone});
  grid.tiers.push_back(phrases);
  grid.tiers.push_back(words);
  grid.tiers.push_back(phones);

  align::TextGridTier accents{kTierAccents, true, {}, {}}, strokes{kTierStrokes, true, {}, {}};
  align::TextGridTier classes{kTierGestureClass, false, {}, {}};
  std::map<int, const db::AnnotationState*> class_of_phrase;
  for (const db::AnnotationState& s : items) {
    if (s.item.kind == "gesture_class") {
      class_of_phrase[s.item.phrase] = &s;
      continue;
    }
    if (s.item.kind != "pitch_accent" && s.item.kind != "stroke") continue;
    // "proposed 0.74 r1 long #p3.0": state, score and rank (of a proposal), word or side, key.
    std::string label = s.state;
    if (s.item.proposal_id != 0) label += " " + score_text(s.score) + " r" + std::to_string(s.rank);
    label += " " + (s.item.kind == "stroke" ? s.item.side : s.label);
    while (label.back() == ' ') label.pop_back();
    label += " #" + item_key(s);
    (s.item.kind == "pitch_accent" ? accents : strokes).points.push_back({s.time_s, label});
  }
  for (align::TextGridTier* t : {&accents, &strokes}) {
    // Praat keeps a point tier's points in time order, one per time.
    std::stable_sort(t->points.begin(), t->points.end(),
                     [](const auto& x, const auto& y) { return x.time_s < y.time_s; });
    for (std::size_t i = 1; i < t->points.size(); ++i)
      if (t->points[i].time_s <= t->points[i - 1].time_s)
        t->points[i].time_s = t->points[i - 1].time_s + 1e-4;
  }
  for (const db::AlignedPhraseRecord& p : a.phrases) {
    auto found = class_of_phrase.find(p.position);
    classes.intervals.push_back({p.start_s, p.end_s,
                                 found == class_of_phrase.end()
                                     ? ""
                                     : found->second->label + " #" + item_key(*found->second)});
  }
  grid.tiers.push_back(accents);
  grid.tiers.push_back(strokes);
  grid.tiers.push_back(classes);
  return align::textgrid_text(grid);
}

std::vector<PlannedChange> textgrid_changes(db::Catalog& catalog, const TakeAnalysis& a,
                                            const std::string& session, std::string_view bytes,
                                            const std::string& source) {
  const std::vector<db::AnnotationState> items = catalog.annotations(a.take.id);
  const align::TextGrid grid = align::parse_textgrid(bytes, source);
  const align::TextGridTier* swh = grid.tier(kTierSwh);
  if (!swh || swh->intervals.empty()) {
    throw Error(Errc::conflict, "the TextGrid has no \"swh\" tier: it was not exported by swh",
                ErrorPosition::of(source), "export the take with `swh review export`");
  }
  std::string header_label;
  for (const align::TextGridInterval& i : swh->intervals) header_label += i.text;
  const Header header = parse_header(header_label);
  if (header.session != session || header.take != a.take.name) {
    throw Error(Errc::conflict,
                "the TextGrid is of take " + header.take + " of session " + header.session +
                    ", not of " + a.take.name + " of " + session,
                ErrorPosition::of(source), "import it to the take it was exported from");
  }
  if (!a.alignment || header.alignment != std::to_string(a.alignment->id)) {
    throw Error(Errc::conflict,
                "take " + a.take.name + " was aligned again since the TextGrid was exported",
                ErrorPosition::of(source),
                "export the take again (`swh review export`) and redo the edits there");
  }
  if (std::abs(grid.end_s - take_duration(a)) > 0.05) {
    throw beyond_recognition(source, "it ends at " + score_text(grid.end_s) + " s, the take at " +
                                         score_text(take_duration(a)) + " s");
  }
  const align::TextGridTier* words = grid.tier(kTierWords);
  std::vector<std::string> said;
  if (words) {
    for (const align::TextGridInterval& i : words->intervals)
      if (!i.text.empty()) said.push_back(i.text);
  }
  if (said.size() != a.words.size()) {
    throw beyond_recognition(source, "its words tier holds " + std::to_string(said.size()) +
                                         " words, the take's alignment " +
                                         std::to_string(a.words.size()));
  }
  for (std::size_t w = 0; w < said.size(); ++w) {
    if (said[w] != a.words[w].display) {
      throw beyond_recognition(source, "word " + std::to_string(w + 1) + " is \"" + said[w] +
                                           "\" where the take says \"" + a.words[w].display + "\"");
    }
  }

  std::vector<PlannedChange> out;
  const std::map<std::int64_t, const db::AnnotationState*> proposals = by_proposal(items);
  std::map<std::int64_t, const db::AnnotationState*> added;
  for (const db::AnnotationState& s : items)
    if (!s.item.proposal_id) added[s.item.id] = &s;
  auto exported_version = [&](const db::AnnotationState& s) {
    auto v = header.versions.find(s.item.proposal_id ? "p" + std::to_string(s.item.proposal_id)
                                                     : "i" + std::to_string(s.item.id));
    return v == header.versions.end() ? -1 : v->second;
  };
  // An item as the file was exported with it.
  auto as_exported = [&](const db::AnnotationState& now, int version) {
    std::optional<db::AnnotationState> then;
    if (version == now.version) {
      then = now;
    } else if (now.item.id != 0) {
      then = catalog.annotation_at(now.item.id, version);
    }
    if (!then) {
      throw beyond_recognition(source, "it names version " + std::to_string(version) + " of #" +
                                           item_key(now) + ", which the item never had");
    }
    return *then;
  };

  for (const char* tier_name : {kTierAccents, kTierStrokes}) {
    const std::string kind = tier_name == std::string(kTierAccents) ? "pitch_accent" : "stroke";
    const align::TextGridTier* tier = grid.tier(tier_name);
    if (!tier)
      throw beyond_recognition(source, std::string("its tier \"") + tier_name + "\" is gone");
    std::map<std::string, bool> present;
    for (const align::TextGridPoint& point : tier->points) {
      ItemKey key;
      const std::string text = label_text(point.mark);
      if (!parse_item_key(point.mark, key)) {
        // A point the analyst added.
        PlannedChange c;
        c.kind = kind;
        c.action = "added";
        c.phrase = phrase_at(a, point.time_s);
        c.time_s = c.end_s = point.time_s;
        std::string rest = text;
        const std::string state = state_of_word(first_word(rest));
        if (!state.empty()) rest = rest.substr(std::min(rest.size(), first_word(rest).size() + 1));
        if (kind == "stroke") {
          const std::string side = ascii_lowercase(first_word(rest));
          if (side == "left" || side == "right") c.side = side;
        }
        c.label = rest;
        out.push_back(c);
        continue;
      }
      const db::AnnotationState* now = nullptr;
      if (key.proposal) {
        auto f = proposals.find(key.id);
        if (f != proposals.end()) now = f->second;
      } else {
        auto f = added.find(key.id);
        if (f != added.end()) now = f->second;
      }
      if (!now || now->item.kind != kind) {
        throw beyond_recognition(source, std::string("the point \"") + point.mark + "\" in \"" +
                                             tier_name + "\" names no " + kind + " of this take");
      }
      present[item_key(*now).substr(0, item_key(*now).find('.'))] = true;
      const db::AnnotationState exported = as_exported(*now, key.version);
      const db::AnnotationState* was = &exported;
      std::string state = state_of_word(first_word(text));
      if (state.empty()) {
        throw Error(Errc::invalid_argument,
                    "the point at " + score_text(point.time_s) + " s in \"" + tier_name +
                        "\" says \"" + first_word(text) + "\"",
                    ErrorPosition::of(source),
                    "begin its label with confirmed (ok) or rejected (x), or leave proposed");
      }
      const bool moved = std::abs(point.time_s - was->time_s) > kUnmoved_s;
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
      if (state == "rejected" && was->state != "rejected") {
        c.action = "rejected";
      } else if (moved && state != "rejected") {
        c.action = "moved";
      } else if (state == "confirmed" && was->state != "confirmed") {
        c.action = "confirmed";
      } else {
        continue;  // as it was
      }
      out.push_back(c);
    }
    // A point deleted: rejected.
    for (const db::AnnotationState& s : items) {
      if (s.item.kind != kind) continue;
      const std::string k = item_key(s);
      if (present.count(k.substr(0, k.find('.')))) continue;
      const int version = exported_version(s);
      if (version < 0) continue;  // made after the export: not in this file
      const db::AnnotationState was = as_exported(s, version);
      if (was.state == "rejected") continue;
      PlannedChange c;
      c.proposal_id = s.item.proposal_id;
      c.item_id = s.item.proposal_id ? 0 : s.item.id;
      c.kind = kind;
      c.phrase = s.item.phrase;
      c.side = s.item.side;
      c.base_version = version;
      c.action = "rejected";
      c.from_s = c.time_s = c.end_s = was.time_s;
      c.label = s.item.proposal_id ? "" : was.label;
      out.push_back(c);
    }
  }

  const align::TextGridTier* classes = grid.tier(kTierGestureClass);
  if (!classes) throw beyond_recognition(source, "its tier \"gesture class\" is gone");
  for (const align::TextGridInterval& i : classes->intervals) {
    const int phrase = phrase_at(a, 0.5 * (i.start_s + i.end_s));
    // Gaps between phrases come back as empty intervals; only a phrase's own interval counts.
    const std::string typed = label_text(i.text);
    if (phrase < 0 || typed.empty()) continue;
    const std::string cls = gesture_class_of(typed);
    if (cls.empty()) {
      throw Error(Errc::invalid_argument,
                  "the gesture class of phrase " + std::to_string(phrase) + " is \"" + typed + "\"",
                  ErrorPosition::of(source), "write descriptive (d) or expressive (e)");
    }
    const db::AnnotationState* now = nullptr;
    for (const db::AnnotationState& s : items)
      if (s.item.kind == "gesture_class" && s.item.phrase == phrase) now = &s;
    ItemKey key;
    const bool keyed =
        parse_item_key(i.text, key) && now && !key.proposal && key.id == now->item.id;
    const int version = keyed ? key.version : (now ? exported_version(*now) : -1);
    // Compared with the class the file was exported with (none, when it had none).
    std::string before;
    if (now && version > 0) before = as_exported(*now, version).label;
    if (before == cls) continue;
    PlannedChange c;
    c.kind = "gesture_class";
    c.phrase = phrase;
    c.action = "classified";
    c.time_s = i.start_s;
    c.end_s = i.end_s;
    c.label = cls;
    if (now) {
      c.item_id = now->item.id;
      c.base_version = std::max(version, 0);
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace swh::review
