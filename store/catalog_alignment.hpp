// The catalog's forced alignments of takes: words, phones and phrases of each run (tables
// alignments, aligned_words, aligned_phones, aligned_phrases).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/catalog_part.hpp"

namespace swh::store {

struct AlignmentRecord {
  std::int64_t id = 0;
  std::int64_t take_id = 0;
  std::int64_t stream_id = 0;  // the audio aligned
  std::string aligner;         // align::kAlignerVersion
  std::string text;
  double duration_s = 0, score = 0, loop_score = 0, mismatch = 0;
  bool suspect = false;
  std::string suspect_words;  // JSON array
  std::string generated;      // JSON array: pronunciations made by espeak-ng
  std::string note;
  std::string created_at;
};

struct AlignedWordRecord {
  int position = 0;
  std::string token, display, variant, pronunciation;
  double start_s = 0, end_s = 0, mismatch = 0;
  int phrase = 0;
};

struct AlignedPhoneRecord {
  int word = 0, position = 0;
  std::string phone;
  double start_s = 0, end_s = 0;
};

struct AlignedPhraseRecord {
  int position = 0;
  std::string edge_id, text;
  double start_s = 0, end_s = 0;
  int first_word = 0, last_word = 0;
};

// Alignments are history: each run appends one; the latest is the take's current one.
class AlignmentTable : public CatalogPart {
 public:
  using CatalogPart::CatalogPart;

  std::int64_t add(const AlignmentRecord& alignment, const std::vector<AlignedWordRecord>& words,
                   const std::vector<AlignedPhoneRecord>& phones,
                   const std::vector<AlignedPhraseRecord>& phrases);
  std::optional<AlignmentRecord> latest(std::int64_t take_id);
  std::vector<AlignedWordRecord> words(std::int64_t alignment_id);
  std::vector<AlignedPhoneRecord> phones(std::int64_t alignment_id);
  std::vector<AlignedPhraseRecord> phrases(std::int64_t alignment_id);
};

}  // namespace swh::store
