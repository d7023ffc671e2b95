// The language model's unigrams through sphinxbase's reader.
#include "align/word_prior.hpp"

#include <sphinxbase/err.h>
#include <sphinxbase/logmath.h>
#include <sphinxbase/ngram_model.h>

#include <filesystem>

#include "swh/error.hpp"

namespace swh::align {

struct WordPrior::Model {
  logmath_t* log_math = nullptr;
  ngram_model_t* unigrams = nullptr;
  ~Model() {
    if (unigrams) ngram_model_free(unigrams);
    if (log_math) logmath_free(log_math);
  }
};

WordPrior::WordPrior(const std::string& path) : model_(std::make_unique<Model>()) {
  if (!std::filesystem::is_regular_file(path))
    throw Error(Errc::not_found, "there is no language model here", ErrorPosition::of(path),
                "reinstall pocketsphinx-en-us (scripts/bootstrap)");
  err_set_logfp(nullptr);
  model_->log_math = logmath_init(1.0001, 0, 0);
  model_->unigrams = ngram_model_read(nullptr, path.c_str(), NGRAM_AUTO, model_->log_math);
  if (!model_->unigrams)
    throw Error(Errc::format_error, "sphinxbase cannot read this language model",
                ErrorPosition::of(path), "reinstall pocketsphinx-en-us (scripts/bootstrap)");
}

WordPrior::~WordPrior() = default;

std::optional<double> WordPrior::log_probability(const std::string& word) const {
  ngram_model_t* lm = model_->unigrams;
  if (ngram_wid(lm, word.c_str()) == ngram_unknown_wid(lm)) return std::nullopt;
  return logmath_log_to_ln(model_->log_math, ngram_score(lm, word.c_str(), nullptr));
}

}  // namespace swh::align
