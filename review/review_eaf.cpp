// Takes out to ELAN and analysts' edits back in.
#include "review/review_eaf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/text.hpp"
#include "prosody/gestures.hpp"
#include "swh/error.hpp"

namespace swh::review {
namespace {

std::int64_t ms(double s) {
  return std::llround(s * 1000);
}

formats::EafAnnotation span(double from_s, double to_s, const std::string& value) {
  formats::EafAnnotation a;
  a.start_ms = ms(from_s);
  a.end_ms = std::max(ms(to_s), *a.start_ms + 1);
  a.value = value;
  return a;
}

// Points as annotations centred on them, 20 ms wide or less where neighbours are closer: ELAN
// keeps a tier's annotations apart.
std::vector<formats::EafAnnotation> points(std::vector<std::pair<double, std::string>> marks) {
  std::sort(marks.begin(), marks.end());
  std::vector<formats::EafAnnotation> out;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const std::int64_t at = ms(marks[i].first);
    std::int64_t half = 10;
    if (i > 0) half = std::min(half, (at - ms(marks[i - 1].first)) / 2);
    if (i + 1 < marks.size()) half = std::min(half, (ms(marks[i + 1].first) - at) / 2);
    half = std::max<std::int64_t>(half, 1);
    formats::EafAnnotation a;
    a.start_ms = at - half;
    a.end_ms = at + half;
    a.value = marks[i].second;
    out.push_back(a);
  }
  return out;
}

std::string csv_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

EafExport review_eaf(const TakeAnalysis& a, const std::vector<store::AnnotationState>& items,
                     const std::string& session, const std::vector<formats::EafMedia>& media,
                     const std::string& effort_file) {
  if (!a.alignment || a.phrases.empty()) {
    ErrorPosition where;
    where.source = a.take.name;
    throw Error(Errc::invalid_argument, "take " + a.take.name + " is not aligned to its line",
                where, "`swh align --session " + session + "` first");
  }
  formats::EafDocument d;
  d.author = "swh";
  d.date = store::utc_now();
  d.media = media;
  d.properties.push_back({"swh", review_header(a, items, session)});
  auto tier = [&](const char* id, const char* type,
                  std::vector<formats::EafAnnotation> annotations) {
    d.tiers.push_back({id, type, "", "", std::move(annotations)});
  };
  tier(kTierSwh, "default", {span(0, a.duration_s(), review_header(a, items, session))});
  std::vector<formats::EafAnnotation> phrases, words, phones, classes, left, right, notes;
  for (const store::AlignedPhraseRecord& p : a.phrases)
    phrases.push_back(span(p.start_s, p.end_s, p.text + " [" + p.edge_id + "]"));
  for (const store::AlignedWordRecord& w : a.words)
    words.push_back(span(w.start_s, w.end_s, w.display));
  for (const store::AlignedPhoneRecord& p : a.phones)
    phones.push_back(span(p.start_s, p.end_s, p.phone));
  std::vector<std::pair<double, std::string>> accents, strokes;
  for (const store::AnnotationState& s : items) {
    if (s.item.kind == store::AnnotationKind::pitch_accent)
      accents.push_back({s.time_s, point_label(s)});
    if (s.item.kind == store::AnnotationKind::stroke) strokes.push_back({s.time_s, point_label(s)});
    const bool rejected = s.state == store::AnnotationAction::rejected;
    if (s.item.kind == store::AnnotationKind::note && !rejected)
      notes.push_back(span(s.time_s, s.end_s, s.label));
    if (s.item.kind == store::AnnotationKind::phase && s.end_s > s.time_s && !rejected) {
      formats::EafAnnotation phase = span(s.time_s, s.end_s, s.label);
      phase.cve_ref = "phase_" + s.label;
      (s.item.side == "left" ? left : right).push_back(phase);
    }
  }
  for (const store::AlignedPhraseRecord& p : a.phrases) {
    std::string value;
    for (const store::AnnotationState& s : items)
      if (s.item.kind == store::AnnotationKind::gesture_class && s.item.phrase == p.position)
        value = s.label + " #" + item_key(s);
    formats::EafAnnotation c = span(p.start_s, p.end_s, value);
    if (const std::optional<GestureClass> chosen = gesture_class_of(value))
      c.cve_ref = "class_" + std::string(kGestureClassNames[*chosen]);
    classes.push_back(c);
  }
  tier(kTierPhrases, "default", phrases);
  tier(kTierWords, "default", words);
  tier(kTierPhones, "default", phones);
  tier(kTierAccents, "default", points(accents));
  tier(kTierStrokes, "default", points(strokes));
  tier(kTierGestureClass, "gesture class", classes);
  for (std::vector<formats::EafAnnotation>* phases : {&left, &right}) {
    std::sort(phases->begin(), phases->end(),
              [](const auto& x, const auto& y) { return *x.start_ms < *y.start_ms; });
  }
  tier(kTierPhasesLeft, "gesture phase", left);
  tier(kTierPhasesRight, "gesture phase", right);
  std::sort(notes.begin(), notes.end(),
            [](const auto& x, const auto& y) { return *x.start_ms < *y.start_ms; });
  tier(kTierNotes, "default", notes);
  d.linguistic_types = {{"default", "", true},
                        {"gesture class", "gesture class", true},
                        {"gesture phase", "gesture phases", true}};
  formats::EafVocabulary phases{
      "gesture phases", "Gesture phases (Kita, van Gijn & van der Hulst 1998)", {}};
  for (std::string_view name : prosody::kGesturePhaseNames)
    phases.entries.push_back({"phase_" + std::string(name), std::string(name)});
  d.vocabularies = {{"gesture class",
                     "How a phrase's gesture relates to its words (Stone et al. 2004)",
                     {{"class_descriptive", "descriptive"}, {"class_expressive", "expressive"}}},
                    phases};

  EafExport out;
  if (a.effort) {
    d.linked_files.push_back({"file://" + effort_file, "text/plain",
                              "./" + std::filesystem::path(effort_file).filename().string(),
                              std::nullopt});
    out.effort_csv = "time_s";
    for (const prosody::HandEffort& h : a.effort->hands) {
      const std::string side(prosody::kSideNames[h.side]);
      out.effort_csv += "," + side + "_speed_m_s," + side + "_energy_j_kg";
    }
    out.effort_csv += "\n";
    for (std::size_t f = 0; f < a.effort->frames; ++f) {
      out.effort_csv += csv_number(a.frame_time(f));
      for (const prosody::HandEffort& h : a.effort->hands)
        out.effort_csv += "," + csv_number(h.speed[f]) + "," + csv_number(h.energy[f]);
      out.effort_csv += "\n";
    }
  }
  out.eaf = formats::eaf_text(d);
  return out;
}

std::vector<formats::EafMedia> take_media(store::Store& store, const TakeAnalysis& a,
                                          const std::string& audio_copy) {
  std::vector<formats::EafMedia> media = {
      {"file://" + audio_copy, "audio/x-wav",
       "./" + std::filesystem::path(audio_copy).filename().string(), std::nullopt}};
  store::Catalog& catalog = store.catalog();
  for (const store::StreamRecord& s : catalog.streams().of_take(a.take.id)) {
    if (s.kind != StreamKind::video) continue;
    std::optional<store::ObjectRecord> object = catalog.files().find_object(s.sha256);
    if (!object) continue;
    double offset = 0;
    if (std::optional<store::OverrideRecord> set = catalog.streams().latest_override(s.id)) {
      offset = set->offset_s;
    } else if (std::optional<store::SyncRecord> placed = catalog.streams().sync(s.id)) {
      offset = placed->offset_s;
    }
    const std::string ext =
        ascii_lowercase(std::filesystem::path(s.file_name).extension().string());
    media.push_back({"file://" + store.absolute(object->path),
                     ext == ".mp4"   ? "video/mp4"
                     : ext == ".mov" ? "video/quicktime"
                                     : "video/*",
                     "", -ms(offset)});
  }
  return media;
}

std::vector<PlannedChange> eaf_changes(store::Catalog& catalog, const TakeAnalysis& analysis,
                                       const std::string& session, std::string_view bytes,
                                       const std::string& source,
                                       std::vector<std::string>* warnings) {
  const formats::EafDocument d = formats::parse_eaf(bytes, source);
  if (warnings) warnings->insert(warnings->end(), d.warnings.begin(), d.warnings.end());
  ReviewMarks marks;
  marks.format = "EAF";
  marks.unmoved_s = 0.0015;
  marks.header = d.property("swh");
  auto in_time_order = [](std::vector<formats::EafAnnotation> all) {
    std::erase_if(all, [](const formats::EafAnnotation& a) { return !a.start_ms || !a.end_ms; });
    std::stable_sort(all.begin(), all.end(),
                     [](const auto& x, const auto& y) { return *x.start_ms < *y.start_ms; });
    return all;
  };
  if (const formats::EafTier* swh = d.tier(kTierSwh)) {
    for (const formats::EafAnnotation& a : in_time_order(swh->annotations)) {
      marks.end_s = static_cast<double>(*a.end_ms) / 1000;
      if (marks.header.empty()) marks.header = a.value;
    }
  }
  if (const formats::EafTier* words = d.tier(kTierWords)) {
    for (const formats::EafAnnotation& a : in_time_order(words->annotations))
      if (!a.value.empty()) marks.words.push_back(a.value);
  }
  auto centres = [&](const char* id) -> std::optional<std::vector<ReviewMarks::Point>> {
    const formats::EafTier* t = d.tier(id);
    if (!t) return std::nullopt;
    std::vector<ReviewMarks::Point> out;
    for (const formats::EafAnnotation& a : in_time_order(t->annotations))
      out.push_back({static_cast<double>(*a.start_ms + *a.end_ms) / 2000, a.value});
    return out;
  };
  marks.accents = centres(kTierAccents);
  marks.strokes = centres(kTierStrokes);
  auto spans = [&](const char* id) -> std::optional<std::vector<ReviewMarks::Span>> {
    const formats::EafTier* t = d.tier(id);
    if (!t) return std::nullopt;
    std::vector<ReviewMarks::Span> out;
    for (const formats::EafAnnotation& a : in_time_order(t->annotations))
      out.push_back({static_cast<double>(*a.start_ms) / 1000, static_cast<double>(*a.end_ms) / 1000,
                     a.value});
    return out;
  };
  marks.classes = spans(kTierGestureClass);
  marks.phases_left = spans(kTierPhasesLeft);
  marks.phases_right = spans(kTierPhasesRight);
  marks.notes = spans(kTierNotes);
  return marks_changes(catalog, analysis, session, marks, source);
}

}  // namespace swh::review
