// swh's own forced aligner (issue 25, in progress beside the pocketsphinx one in
// align/aligner.hpp, which it is to replace): the features the pocketsphinx-en-us model was
// trained on computed by swh (align/sphinx_features.hpp), its senones scored as pocketsphinx
// scores them (align/senone_scores.hpp), and a Viterbi search (align/viterbi.hpp) over a
// network of the words in order (align/hmm_network.hpp): each by any of its pronunciations in
// the CMU dictionary, cross-word triphones, an optional pause around every word. Misreadings
// are paths of that network too: a loop of phones instead of a word (substituted), between two
// words (speech the text lacks: inserted), or a word skipped (deleted). A free phone loop over
// the same frames says how much better context-free phones fit the voice anyway; the
// misreadings' loops are charged that much a frame, so that only a word far worse than the
// voice's usual is taken for another.
//
//   ViterbiAligner aligner;                 // loads the model and dictionary (about 0.2 s)
//   Alignment a = aligner.align(samples, 48000, {"she", "had", "your", "dark", "suit"});
//   a.misreads                              // what was not read as written
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "align/aligner.hpp"

namespace swh::align {

struct ViterbiAlignOptions {
  double pause_probability = 0.1;  // of a pause between two words
  bool phones = true;              // phone times in every word
  // Misreadings looked for, and the free phone loop that gives `mismatch`.
  bool check = true;
  bool refine = true;            // word edges next to a pause below the frame (refine_pause_edges)
  double suspect_mismatch = 25;  // as AlignOptions::suspect_mismatch
  // The misreadings' weights (ln), from the calibration docs/align.md describes.
  double substitution_log = -60, insertion_log = -60, deletion_log = -80, misread_phone_log = -12;
};

class ViterbiAligner {
 public:
  // Throws swh::Error (not_found: the model or dictionary; format_error: a damaged model file).
  explicit ViterbiAligner(const AlignerModel& model = {});
  ~ViterbiAligner();
  ViterbiAligner(const ViterbiAligner&) = delete;
  ViterbiAligner& operator=(const ViterbiAligner&) = delete;

  // As Aligner::align; misreadings are in Alignment::misreads, their words in suspect_words.
  Alignment align(std::span<const float> samples, int sample_rate,
                  const std::vector<std::string>& words, const ViterbiAlignOptions& options = {});

  // As Aligner::fit: each text's forced score per frame over the audio (pocketsphinx's units),
  // the audio evaluated once; nullopt for a text that cannot be fitted.
  std::vector<std::optional<double>> fit(std::span<const float> samples, int sample_rate,
                                         const std::vector<std::vector<std::string>>& candidates);

  // The pronunciation the dictionary (or espeak-ng, then added) gives a word: "DH AH".
  std::string pronunciation(const std::string& word);

 private:
  struct Models;
  const std::vector<std::vector<std::string>>& pronunciations(const std::string& word,
                                                              std::vector<std::string>* generated);
  std::unique_ptr<Models> models_;
};

}  // namespace swh::align
