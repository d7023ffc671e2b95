// Takes out to Praat TextGrids and analysts' edits back in.
#include "review/review_textgrid.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

#include "formats/textgrid.hpp"
#include "swh/error.hpp"

namespace swh::review {

std::string review_textgrid(const TakeAnalysis& a, const std::vector<store::AnnotationState>& items,
                            const std::string& session) {
  if (!a.alignment || a.phrases.empty()) {
    ErrorPosition where;
    where.source = a.take.name;
    throw Error(Errc::invalid_argument, "take " + a.take.name + " is not aligned to its line",
                where, "`swh align --session " + session + "` first");
  }
  formats::TextGrid grid;
  grid.end_s = a.duration_s();
  grid.tiers.push_back({kTierSwh, false, {{0, grid.end_s, review_header(a, items, session)}}, {}});
  formats::TextGridTier phrases{kTierPhrases, false, {}, {}}, words{kTierWords, false, {}, {}},
      phones{kTierPhones, false, {}, {}};
  for (const store::AlignedPhraseRecord& p : a.phrases)
    phrases.intervals.push_back({p.start_s, p.end_s, p.text + " [" + p.edge_id + "]"});
  for (const store::AlignedWordRecord& w : a.words)
    words.intervals.push_back({w.start_s, w.end_s, w.display});
  for (const store::AlignedPhoneRecord& p : a.phones)
    phones.intervals.push_back({p.start_s, p.end_s, p.phone});
  grid.tiers.push_back(phrases);
  grid.tiers.push_back(words);
  grid.tiers.push_back(phones);

  formats::TextGridTier accents{kTierAccents, true, {}, {}}, strokes{kTierStrokes, true, {}, {}};
  formats::TextGridTier classes{kTierGestureClass, false, {}, {}};
  std::map<int, const store::AnnotationState*> class_of_phrase;
  for (const store::AnnotationState& s : items) {
    if (s.item.kind == store::AnnotationKind::gesture_class) {
      class_of_phrase[s.item.phrase] = &s;
      continue;
    }
    if (s.item.kind != store::AnnotationKind::pitch_accent &&
        s.item.kind != store::AnnotationKind::stroke)
      continue;
    (s.item.kind == store::AnnotationKind::pitch_accent ? accents : strokes)
        .points.push_back({s.time_s, point_label(s)});
  }
  for (formats::TextGridTier* t : {&accents, &strokes}) {
    // Praat keeps a point tier's points in time order, one per time.
    std::stable_sort(t->points.begin(), t->points.end(),
                     [](const auto& x, const auto& y) { return x.time_s < y.time_s; });
    for (std::size_t i = 1; i < t->points.size(); ++i)
      if (t->points[i].time_s <= t->points[i - 1].time_s)
        t->points[i].time_s = t->points[i - 1].time_s + 1e-4;
  }
  for (const store::AlignedPhraseRecord& p : a.phrases) {
    auto found = class_of_phrase.find(p.position);
    classes.intervals.push_back({p.start_s, p.end_s,
                                 found == class_of_phrase.end()
                                     ? ""
                                     : found->second->label + " #" + item_key(*found->second)});
  }
  grid.tiers.push_back(accents);
  grid.tiers.push_back(strokes);
  grid.tiers.push_back(classes);
  return formats::textgrid_text(grid);
}

std::vector<PlannedChange> textgrid_changes(store::Catalog& catalog, const TakeAnalysis& analysis,
                                            const std::string& session, std::string_view bytes,
                                            const std::string& source,
                                            std::vector<std::string>* warnings) {
  const formats::TextGrid grid = formats::parse_textgrid(bytes, source);
  if (warnings) warnings->insert(warnings->end(), grid.warnings.begin(), grid.warnings.end());
  ReviewMarks marks;
  marks.format = "TextGrid";
  marks.end_s = grid.end_s;
  if (const formats::TextGridTier* swh = grid.tier(kTierSwh)) {
    for (const formats::TextGridInterval& i : swh->intervals) marks.header += i.text;
  }
  if (const formats::TextGridTier* words = grid.tier(kTierWords)) {
    for (const formats::TextGridInterval& i : words->intervals)
      if (!i.text.empty()) marks.words.push_back(i.text);
  }
  auto points = [&](const char* name) -> std::optional<std::vector<ReviewMarks::Point>> {
    const formats::TextGridTier* tier = grid.tier(name);
    if (!tier) return std::nullopt;
    std::vector<ReviewMarks::Point> out;
    for (const formats::TextGridPoint& p : tier->points) out.push_back({p.time_s, p.mark});
    return out;
  };
  marks.accents = points(kTierAccents);
  marks.strokes = points(kTierStrokes);
  if (const formats::TextGridTier* classes = grid.tier(kTierGestureClass)) {
    marks.classes.emplace();
    for (const formats::TextGridInterval& i : classes->intervals)
      marks.classes->push_back({i.start_s, i.end_s, i.text});
  }
  return marks_changes(catalog, analysis, session, marks, source);
}

}  // namespace swh::review
