// swh's own forced alignment: the take's features, the network of its words (and
// misreadings), the Viterbi search, and a free phone loop over the same scores.
#include "align/viterbi_aligner.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "align/acoustic_model.hpp"
#include "align/hmm_network.hpp"
#include "align/pronouncer.hpp"
#include "align/pronouncing_dictionary.hpp"
#include "align/senone_scores.hpp"
#include "align/sphinx_features.hpp"
#include "align/viterbi.hpp"
#include "swh/error.hpp"

namespace swh::align {
namespace {

constexpr int kRate = 16000;
constexpr double kFrame_s = 0.01;  // the model's 100 frames a second
// Paths further than this below the frame's best are dropped (nats; pocketsphinx's default
// beam is 110). Wide: a misread word's loop starts well below the text's path.
constexpr double kBeam = 400;

std::string joined(const std::vector<std::string>& phones) {
  std::string out;
  for (const std::string& p : phones) out += (out.empty() ? "" : " ") + p;
  return out;
}

[[noreturn]] void throw_unfitted() {
  throw Error(Errc::format_error, "the speech could not be fitted to the words at all", {},
              "check that the take holds this line, or align it against the right text");
}

// The score of a path over frames [first, last): its nodes' scores, a node that straddles an
// edge counted by the share of its frames inside.
double path_score_between(const ViterbiPath& path, int first, int last) {
  double sum = 0;
  for (const PathNode& n : path.nodes) {
    const int begin = n.states[0], frames = n.end - begin;
    const int overlap = std::min(last, n.end) - std::max(first, begin);
    if (overlap > 0 && frames > 0) sum += n.score * overlap / frames;
  }
  return sum;
}

}  // namespace

struct ViterbiAligner::Models {
  AcousticModel acoustic;
  PronouncingDictionary dictionary;
  SenoneScorer scorer;
  HmmNetwork loop;  // the free phone loop
  Models(const AlignerModel& files)
      : acoustic(read_acoustic_model(files.acoustic_model)),
        dictionary(read_pronouncing_dictionary(files.dictionary)),
        scorer(acoustic),
        loop(phone_loop_network(acoustic)) {}
};

ViterbiAligner::ViterbiAligner(const AlignerModel& model)
    : models_(std::make_unique<Models>(model)) {}

ViterbiAligner::~ViterbiAligner() = default;

const std::vector<std::vector<std::string>>& ViterbiAligner::pronunciations(
    const std::string& word, std::vector<std::string>* generated) {
  PronouncingDictionary& dictionary = models_->dictionary;
  if (const auto& known = dictionary.pronunciations(word); !known.empty()) return known;
  // A hyphenated compound the dictionary lacks is its parts said in a row ("ill-disposed").
  Phones phones;
  bool all_known = word.find('-') != std::string::npos;
  for (std::size_t begin = 0; all_known && begin <= word.size();) {
    const std::size_t end = std::min(word.find('-', begin), word.size());
    const std::string part = word.substr(begin, end - begin);
    if (!part.empty()) {
      const auto& of_part = dictionary.pronunciations(part);
      if (of_part.empty()) {
        all_known = false;
      } else {
        phones.insert(phones.end(), of_part.front().begin(), of_part.front().end());
      }
    }
    begin = end + 1;
  }
  if (!all_known || phones.empty()) {
    phones.clear();
    std::istringstream said(espeak_pronunciation(word).phones);
    for (std::string p; said >> p;) phones.push_back(p);
    if (phones.empty()) {
      throw Error(Errc::unsupported, "no pronunciation could be made for \"" + word + "\"",
                  ErrorPosition::of(word), "spell the word as it is said");
    }
    if (generated) generated->push_back(word + ": " + joined(phones));
  }
  dictionary.add(word, std::move(phones));
  return dictionary.pronunciations(word);
}

std::string ViterbiAligner::pronunciation(const std::string& word) {
  return joined(pronunciations(word, nullptr).front());
}

std::vector<std::optional<double>> ViterbiAligner::fit(
    std::span<const float> samples, int sample_rate,
    const std::vector<std::vector<std::string>>& candidates) {
  if (samples.empty()) throw Error(Errc::invalid_argument, "nothing to fit: no audio");
  const Models& m = *models_;
  const std::vector<SphinxFeature> features =
      sphinx_features(sphinx_cepstra(dithered_pcm16(resample_to_16k(samples, sample_rate))));
  std::vector<HmmNetwork> networks;
  std::vector<int> senones;
  for (const std::vector<std::string>& words : candidates) {
    if (words.empty()) throw Error(Errc::invalid_argument, "nothing to fit: a text has no words");
    std::vector<std::vector<Phones>> said;
    for (const std::string& w : words) said.push_back(pronunciations(w, nullptr));
    networks.push_back(forced_network(m.acoustic, said));
    const std::vector<int> used = network_senones(m.acoustic, networks.back());
    senones.insert(senones.end(), used.begin(), used.end());
  }
  // One evaluation of the audio for every text.
  const SenoneScores scores = m.scorer.score(features, senones);
  std::vector<std::optional<double>> fits;
  for (const HmmNetwork& network : networks) {
    const std::optional<ViterbiPath> path = viterbi(m.acoustic, network, scores, {kBeam});
    if (path)
      fits.push_back(path->score / static_cast<double>(features.size()) / kSphinxUnit);
    else
      fits.push_back(std::nullopt);
  }
  return fits;
}

Alignment ViterbiAligner::align(std::span<const float> samples, int sample_rate,
                                const std::vector<std::string>& words,
                                const ViterbiAlignOptions& options) {
  if (words.empty()) throw Error(Errc::invalid_argument, "there are no words to align");
  if (samples.empty()) throw Error(Errc::invalid_argument, "there is no audio to align");
  const Models& m = *models_;
  const std::vector<std::int16_t> audio = dithered_pcm16(resample_to_16k(samples, sample_rate));
  const std::vector<SphinxFeature> features = sphinx_features(sphinx_cepstra(audio));
  const int frames = static_cast<int>(features.size());

  Alignment out;
  out.duration_s = static_cast<double>(audio.size()) / kRate;
  out.frames = frames;
  std::vector<std::vector<Phones>> said;
  for (const std::string& w : words) said.push_back(pronunciations(w, &out.generated));
  ForcedNetworkOptions network_options;
  network_options.pause_probability = options.pause_probability;
  const HmmNetwork forced = forced_network(m.acoustic, said, network_options);
  std::vector<int> senones = network_senones(m.acoustic, forced);
  if (options.check) {
    // The misreadings' loops are of context-independent phones, as the free loop is.
    const std::vector<int> loop = network_senones(m.acoustic, m.loop);
    senones.insert(senones.end(), loop.begin(), loop.end());
  }
  const SenoneScores scores = m.scorer.score(features, senones);
  const std::optional<ViterbiPath> forced_path = viterbi(m.acoustic, forced, scores, {kBeam});
  if (!forced_path) throw_unfitted();
  out.score = forced_path->score / std::max(1, frames) / kSphinxUnit;

  // With the check, the text's path against the free loop's, word by word, tells how much
  // better context-free phones fit this voice anyway (a synthetic or telephone voice fits the
  // model's triphones worse); the misreadings' loops are charged that much a frame, so that
  // only a word far worse than the voice's usual is taken for another.
  std::optional<ViterbiPath> loop_path;
  HmmNetwork misreads;
  std::optional<ViterbiPath> misread_path;
  if (options.check) {
    loop_path = viterbi(m.acoustic, m.loop, scores, {kBeam});
    if (loop_path) {
      out.loop_score = loop_path->score / std::max(1, frames) / kSphinxUnit;
      out.mismatch = out.loop_score - out.score;
      std::vector<double> gaps;
      for (std::size_t k = 0; k < forced_path->nodes.size();) {
        const HmmNode& node = forced.nodes[static_cast<std::size_t>(forced_path->nodes[k].node)];
        std::size_t last = k;
        double score = forced_path->nodes[k].score;
        while (last + 1 < forced_path->nodes.size() &&
               forced.nodes[static_cast<std::size_t>(forced_path->nodes[last + 1].node)].word ==
                   node.word &&
               forced.nodes[static_cast<std::size_t>(forced_path->nodes[last + 1].node)].kind ==
                   node.kind)
          score += forced_path->nodes[++last].score;
        const int first = forced_path->nodes[k].states[0], end = forced_path->nodes[last].end;
        if (node.kind == HmmNodeKind::word && end > first)
          gaps.push_back((path_score_between(*loop_path, first, end) - score) / (end - first));
        k = last + 1;
      }
      std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2),
                       gaps.end());
      network_options.misreads = true;
      network_options.substitution_log = options.substitution_log;
      network_options.insertion_log = options.insertion_log;
      network_options.deletion_log = options.deletion_log;
      network_options.garbage_phone_log = options.misread_phone_log;
      network_options.garbage_frame_log = gaps.empty() ? 0 : -std::max(0.0, gaps[gaps.size() / 2]);
      misreads = forced_network(m.acoustic, said, network_options);
      misread_path = viterbi(m.acoustic, misreads, scores, {kBeam});
    }
  }
  const HmmNetwork& network = misread_path ? misreads : forced;
  const ViterbiPath* path = misread_path ? &*misread_path : &*forced_path;

  // The path, word by word: each word's frames and phones, the pauses around it, and what was
  // said instead or besides.
  struct Span {
    int first = -1, end = -1;
    double score = 0;
    std::vector<const PathNode*> nodes;
  };
  std::vector<Span> word_spans(words.size());
  std::vector<bool> after_pause(words.size(), false), before_pause(words.size(), false),
      substituted(words.size(), false);
  const auto heard = [&](const std::vector<const PathNode*>& nodes) {
    std::vector<std::string> phones;
    for (const PathNode* n : nodes)
      phones.push_back(m.acoustic.ci_phones[static_cast<std::size_t>(
          network.nodes[static_cast<std::size_t>(n->node)].phone)]);
    return joined(phones);
  };
  const std::vector<PathNode>& steps = path->nodes;
  for (std::size_t k = 0; k < steps.size();) {
    const HmmNode& node = network.nodes[static_cast<std::size_t>(steps[k].node)];
    std::size_t last = k;
    while (last + 1 < steps.size()) {
      const HmmNode& next = network.nodes[static_cast<std::size_t>(steps[last + 1].node)];
      if (next.kind != node.kind || next.word != node.word) break;
      ++last;
    }
    Span span;
    span.first = steps[k].states[0];
    span.end = steps[last].end;
    for (std::size_t j = k; j <= last; ++j) {
      span.score += steps[j].score;
      span.nodes.push_back(&steps[j]);
    }
    const auto at = static_cast<std::size_t>(node.word);
    const bool pause_before =
        k == 0 ||
        network.nodes[static_cast<std::size_t>(steps[k - 1].node)].kind == HmmNodeKind::pause;
    const bool pause_after =
        last + 1 == steps.size() ||
        network.nodes[static_cast<std::size_t>(steps[last + 1].node)].kind == HmmNodeKind::pause;
    switch (node.kind) {
      case HmmNodeKind::word:
        word_spans[at] = span;
        after_pause[at] = pause_before;
        before_pause[at] = pause_after;
        break;
      case HmmNodeKind::substituted:
        word_spans[at] = span;
        substituted[at] = true;
        out.misreads.push_back({Misread::Kind::substituted, at, span.first * kFrame_s,
                                span.end * kFrame_s, heard(span.nodes)});
        break;
      case HmmNodeKind::inserted:
        out.misreads.push_back({Misread::Kind::inserted, at, span.first * kFrame_s,
                                span.end * kFrame_s, heard(span.nodes)});
        break;
      case HmmNodeKind::pause:
        break;
    }
    k = last + 1;
  }
  // A word the path skipped was not said: it has no time, at the place it would have had.
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (word_spans[i].first >= 0) continue;
    int at = 0;
    for (std::size_t j = i; j-- > 0;)
      if (word_spans[j].first >= 0) {
        at = word_spans[j].end;
        break;
      }
    word_spans[i].first = word_spans[i].end = at;
    Misread deleted{Misread::Kind::deleted, i, at * kFrame_s, at * kFrame_s, ""};
    const auto later = std::find_if(out.misreads.begin(), out.misreads.end(),
                                    [&](const Misread& r) { return r.start_s > deleted.start_s; });
    out.misreads.insert(later, deleted);
  }
  for (std::size_t i = 0; i < words.size(); ++i) {
    const Span& span = word_spans[i];
    AlignedWord w;
    w.token = words[i];
    w.start_s = span.first * kFrame_s;
    w.end_s = span.end * kFrame_s;
    if (!span.nodes.empty() && !substituted[i]) {
      const HmmNode& first = network.nodes[static_cast<std::size_t>(span.nodes.front()->node)];
      const Phones& chosen = said[i][static_cast<std::size_t>(first.variant)];
      w.pronunciation = joined(chosen);
      w.variant =
          first.variant == 0 ? words[i] : words[i] + "(" + std::to_string(first.variant + 1) + ")";
      if (options.phones)
        for (const PathNode* n : span.nodes)
          w.phones.push_back({chosen[static_cast<std::size_t>(
                                  network.nodes[static_cast<std::size_t>(n->node)].position)],
                              n->states[0] * kFrame_s, n->end * kFrame_s});
    }
    out.words.push_back(std::move(w));
  }
  if (options.refine) refine_pause_edges(audio, out, after_pause, before_pause);
  for (AlignedWord& w : out.words) {
    if (w.phones.empty()) continue;
    w.phones.front().start_s = w.start_s;
    w.phones.back().end_s = w.end_s;
    for (AlignedPhone& p : w.phones) {
      p.start_s = std::clamp(p.start_s, w.start_s, w.end_s);
      p.end_s = std::clamp(p.end_s, p.start_s, w.end_s);
    }
  }
  if (loop_path) {
    for (std::size_t i = 0; i < words.size(); ++i) {
      const Span& span = word_spans[i];
      if (span.end <= span.first) continue;
      out.words[i].mismatch = (path_score_between(*loop_path, span.first, span.end) - span.score) /
                              (span.end - span.first) / kSphinxUnit;
    }
  }
  std::set<std::size_t> listed;
  for (const Misread& r : out.misreads) {
    std::size_t w = r.word;
    if (w >= words.size()) w = words.size() - 1;
    if (listed.insert(w).second) out.suspect_words.push_back(w);
  }
  out.suspect = !out.misreads.empty() || out.mismatch > options.suspect_mismatch;
  return out;
}

}  // namespace swh::align
