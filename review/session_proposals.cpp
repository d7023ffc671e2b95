// Proposals of every aligned take of a session, stored as runs of the proposer.
#include "review/session_proposals.hpp"

#include <algorithm>
#include <map>

#include <nlohmann/json.hpp>

#include "align/pronouncer.hpp"
#include "core/json_text.hpp"
#include "prosody/gestures.hpp"
#include "prosody/prominence.hpp"
#include "store/session.hpp"
#include "swh/error.hpp"

namespace swh::review {
namespace {

// Each phrase's vowels, the stressed vowel of each word marked.
std::vector<prosody::PhraseNuclei> phrase_nuclei(const TakeAnalysis& a) {
  std::vector<prosody::PhraseNuclei> out;
  for (const store::AlignedPhraseRecord& phrase : a.phrases) {
    prosody::PhraseNuclei& nuclei = out.emplace_back();
    nuclei.start_s = phrase.start_s;
    nuclei.end_s = phrase.end_s;
    for (int w = phrase.first_word; w <= phrase.last_word; ++w) {
      std::vector<const store::AlignedPhoneRecord*> vowels;
      for (const store::AlignedPhoneRecord& p : a.phones) {
        if (p.word == w && align::is_cmu_vowel(p.phone)) vowels.push_back(&p);
      }
      const store::AlignedWordRecord& word = a.words[static_cast<std::size_t>(w)];
      if (vowels.empty()) {
        // A word without a vowel ("hmm") is its own syllable, its consonant the nucleus.
        nuclei.nuclei.push_back(
            {word.start_s, word.end_s, word.end_s, static_cast<std::size_t>(w), true});
        continue;
      }
      // espeak-ng and the dictionary can count a word's vowels differently ("fire"): the
      // stress then falls on the nearest vowel the alignment has.
      const int on =
          std::min(align::stressed_vowel(word.token), static_cast<int>(vowels.size()) - 1);
      for (std::size_t v = 0; v < vowels.size(); ++v) {
        nuclei.nuclei.push_back({vowels[v]->start_s, vowels[v]->end_s,
                                 v + 1 < vowels.size() ? vowels[v + 1]->start_s : word.end_s,
                                 static_cast<std::size_t>(w), static_cast<int>(v) == on});
      }
    }
  }
  return out;
}

// The phrase a time falls in, else the nearest within half a second; -1 when none is.
int phrase_at(const std::vector<store::AlignedPhraseRecord>& phrases, double t) {
  int best = -1;
  double nearest = 0.5;
  for (const store::AlignedPhraseRecord& p : phrases) {
    const double away = t < p.start_s ? p.start_s - t : (t > p.end_s ? t - p.end_s : 0);
    if (away <= nearest) {
      nearest = away;
      best = p.position;
      if (away == 0) break;
    }
  }
  return best;
}

void add_accents(const TakeAnalysis& a, std::vector<store::ProposalRecord>& out) {
  const std::vector<prosody::PhraseProminence> found =
      prosody::propose_prominence(a.pitch, a.intensity, phrase_nuclei(a));
  for (std::size_t p = 0; p < found.size(); ++p) {
    int rank = 0;
    for (const prosody::AccentCandidate& c : found[p].accents) {
      store::ProposalRecord r;
      r.kind = store::AnnotationKind::pitch_accent;
      r.phrase = a.phrases[p].position;
      r.label = a.words[c.word].display;
      r.time_s = r.end_s = c.time_s;
      r.score = c.score;
      r.rank = ++rank;
      r.details =
          nlohmann::json{
              {"f0_hz", c.f0_hz},
              {"shape", c.shape == prosody::AccentCandidate::Shape::peak ? "peak" : "rise"},
              {"first", c.first},
              {"last", c.last},
              {"height", c.height},
              {"rise", c.rise},
              {"loudness", c.loudness},
              {"length", c.length},
              {"position", c.position},
              {"stressed", c.stressed}}
              .dump();
      out.push_back(std::move(r));
    }
  }
}

void add_gestures(const TakeAnalysis& a, std::vector<store::ProposalRecord>& out) {
  const std::vector<prosody::GestureProposal> gestures = prosody::propose_gestures(*a.effort);
  std::map<int, int> strokes_in_phrase;
  std::vector<std::pair<double, std::size_t>> by_score;  // rank strokes within their phrase
  for (std::size_t g = 0; g < gestures.size(); ++g) by_score.push_back({-gestures[g].score, g});
  std::sort(by_score.begin(), by_score.end());
  std::vector<int> rank(gestures.size());
  std::vector<int> phrase(gestures.size());
  for (const auto& [negative_score, g] : by_score) {
    phrase[g] = phrase_at(a.phrases, a.motion_time(gestures[g].stroke_peak_s));
    rank[g] = ++strokes_in_phrase[phrase[g]];
  }
  for (std::size_t g = 0; g < gestures.size(); ++g) {
    const prosody::GestureProposal& gesture = gestures[g];
    store::ProposalRecord stroke;
    stroke.kind = store::AnnotationKind::stroke;
    stroke.phrase = phrase[g];
    stroke.side = prosody::kSideNames[gesture.side];
    stroke.label = "stroke peak";
    stroke.time_s = stroke.end_s = a.motion_time(gesture.stroke_peak_s);
    stroke.score = gesture.score;
    stroke.rank = rank[g];
    stroke.gesture = static_cast<int>(g);
    stroke.details = "{}";
    out.push_back(stroke);
    const std::pair<const char*, std::pair<double, double>> phases[] = {
        {"preparation", {gesture.preparation_start_s, gesture.stroke_start_s}},
        {"stroke", {gesture.stroke_start_s, gesture.stroke_end_s}},
        {"hold", {gesture.stroke_end_s, gesture.hold_end_s}},
        {"retraction", {gesture.hold_end_s, gesture.retraction_end_s}}};
    for (const auto& [name, span] : phases) {
      if (span.second <= span.first) continue;  // absent
      store::ProposalRecord phase = stroke;
      phase.kind = store::AnnotationKind::phase;
      phase.label = name;
      phase.time_s = a.motion_time(span.first);
      phase.end_s = a.motion_time(span.second);
      out.push_back(phase);
    }
  }
  // Where each hand is calmest near every join of two phrases, on the motion's clock.
  std::vector<std::pair<double, double>> spans;
  for (const store::AlignedPhraseRecord& p : a.phrases) {
    spans.push_back({a.motion_clock(p.start_s), a.motion_clock(p.end_s)});
  }
  for (const prosody::TransitionPoint& t : prosody::propose_transitions(*a.effort, spans)) {
    store::ProposalRecord r;
    r.kind = store::AnnotationKind::transition;
    r.phrase = a.phrases[t.join].position;  // the phrase it follows
    r.side = prosody::kSideNames[t.side];
    r.label = "after " + a.phrases[t.join].text;
    r.time_s = r.end_s = a.motion_time(t.time_s);
    r.score = t.score;
    r.rank = 1;
    r.details = "{}";
    out.push_back(std::move(r));
  }
}

}  // namespace

std::vector<store::ProposalRecord> propose_take(const TakeAnalysis& analysis) {
  std::vector<store::ProposalRecord> out;
  if (analysis.phrases.empty()) return out;
  add_accents(analysis, out);
  if (analysis.effort) add_gestures(analysis, out);
  return out;
}

std::vector<TakeProposals> propose_session(
    store::Store& store, const std::string& session_name, const SessionProposeOptions& options,
    const std::function<void(const std::string&)>& progress) {
  store::Catalog& catalog = store.catalog();
  const store::SessionRecord session = store::require_session(store, session_name);
  std::vector<store::TakeRecord> takes;
  if (options.take) {
    takes.push_back(store::require_take(catalog, session, *options.take));
  } else {
    takes = catalog.takes().latest_versions(session.id);
  }
  std::vector<TakeProposals> results;
  for (const store::TakeRecord& take : takes) {
    TakeProposals& result = results.emplace_back();
    result.take = take.name;
    if (catalog.annotations().changed_items(take.id) > 0) {
      result.decided = true;
      result.notes.push_back("analysts have decided about its proposals: left as they are");
      continue;
    }
    std::optional<store::AlignmentRecord> alignment = catalog.alignments().latest(take.id);
    if (!alignment || catalog.alignments().phrases(alignment->id).empty()) {
      result.notes.push_back("not aligned to its line: `swh align --session " + session.name +
                             "` first");
      continue;
    }
    // What a run reads; the same version over the same inputs would propose the same again.
    std::vector<store::StreamRecord> streams = catalog.streams().of_take(take.id);
    nlohmann::json inputs = {{"alignment", alignment->id}};
    for (const store::StreamRecord& s : streams) {
      if (s.kind != StreamKind::video)
        inputs[std::string(kStreamKindNames[s.kind]) + ":" + s.file_name] = s.sha256;
    }
    if (const std::optional<store::SolvedMotionRecord> solved =
            catalog.solves().latest_motion(take.id))
      inputs["solved"] = solved->sha256;
    if (std::optional<store::ProposalRunRecord> before = catalog.proposals().latest_run(take.id);
        before && !options.force && before->algorithm == kProposerVersion &&
        before->inputs == json_text(inputs)) {
      result.skipped = true;
      continue;
    }
    if (progress) progress("proposing " + take.name);
    const TakeAnalysis analysis = analyse_take(store, take);
    result.notes = analysis.notes;
    const std::vector<store::ProposalRecord> proposals = propose_take(analysis);
    result.phrases = analysis.phrases.size();
    for (const store::ProposalRecord& p : proposals) {
      result.accents += p.kind == store::AnnotationKind::pitch_accent && p.rank == 1;
      result.strokes += p.kind == store::AnnotationKind::stroke;
      result.transitions += p.kind == store::AnnotationKind::transition;
    }
    std::string note;
    for (const std::string& n : analysis.notes) note += (note.empty() ? "" : "; ") + n;
    sqlite::Transaction change(catalog.database());
    catalog.proposals().add_run(
        {0, take.id, analysis.alignment->id, kProposerVersion, json_text(inputs), note, ""},
        proposals);
    change.commit();
    result.proposed = true;
  }
  return results;
}

}  // namespace swh::review
