// The CMU pronouncing dictionary pocketsphinx-en-us ships (cmudict-en-us.dict: "word PH ON ES",
// alternates as "word(2) …"), read by swh for its own aligner, with the reduced forms of
// function words read speech uses and CMUdict lacks, and espeak-ng's letter-to-sound rules for
// a word it does not have.
//
//   PronouncingDictionary d = read_pronouncing_dictionary(kCmuDictionary);
//   d.pronunciations("the")     // {{"DH", "AH"}, {"DH", "IY"}}
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace swh::align {

inline constexpr const char* kCmuDictionary =
    "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";

using Phones = std::vector<std::string>;

class PronouncingDictionary {
 public:
  // A word's pronunciations in the dictionary's order (lower-case word); empty when it has none.
  const std::vector<Phones>& pronunciations(const std::string& word) const;
  void add(const std::string& word, Phones phones);
  // The `count` words a pronunciation of which is nearest `heard` (phone edit distance, a
  // phone for another of its kind costing half; ties by the word), nearest first.
  std::vector<std::string> nearest(const Phones& heard, std::size_t count) const;

 private:
  struct Entry {
    std::vector<Phones> phones;
    std::vector<std::vector<std::uint16_t>> codes;  // the same, coded for `nearest` (phone_code)
  };
  std::unordered_map<std::string, Entry> entries_;
};

// Throws swh::Error: not_found (the file), format_error naming the line of an entry without
// phones.
PronouncingDictionary read_pronouncing_dictionary(const std::string& path);

}  // namespace swh::align
