// How common a word is, from the unigrams of the language model pocketsphinx-en-us ships
// (en-us.lm.bin, read by sphinxbase): for choosing among words that sound alike what a speaker
// most likely said ("in" over "inn"). The model holds a general English vocabulary of about
// 130,000 words; a word outside it has no prior.
//
//   WordPrior prior(kEnUsLanguageModel);
//   prior.log_probability("in")   // −4.25 (ln)
#pragma once

#include <memory>
#include <optional>
#include <string>

namespace swh::align {

inline constexpr const char* kEnUsLanguageModel =
    "/usr/share/pocketsphinx/model/en-us/en-us.lm.bin";

class WordPrior {
 public:
  // Throws swh::Error (not_found: no such file; format_error: sphinxbase cannot read it).
  explicit WordPrior(const std::string& path);
  ~WordPrior();
  WordPrior(const WordPrior&) = delete;
  WordPrior& operator=(const WordPrior&) = delete;
  // ln P(word), or nullopt for a word the model lacks.
  std::optional<double> log_probability(const std::string& word) const;

 private:
  struct Model;
  std::unique_ptr<Model> model_;
};

}  // namespace swh::align
