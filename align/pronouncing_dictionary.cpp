// Reading cmudict-en-us.dict.
#include "align/pronouncing_dictionary.hpp"

#include <filesystem>
#include <sstream>

#include "core/file.hpp"
#include "swh/error.hpp"

namespace swh::align {
namespace {

// Said so in read speech, and not in CMUdict ("had your" as "hadjer"); "hmm" with a vowel,
// which most speakers give it.
const std::pair<const char*, const char*> kReducedForms[] = {
    {"your", "Y ER"}, {"you", "Y AH"}, {"and", "AH N"}, {"them", "AH M"}, {"hmm", "HH AH M"}};

}  // namespace

const std::vector<Phones>& PronouncingDictionary::pronunciations(const std::string& word) const {
  static const std::vector<Phones> none;
  const auto found = entries_.find(word);
  return found == entries_.end() ? none : found->second;
}

void PronouncingDictionary::add(const std::string& word, Phones phones) {
  std::vector<Phones>& known = entries_[word];
  for (const Phones& p : known)
    if (p == phones) return;
  known.push_back(std::move(phones));
}

PronouncingDictionary read_pronouncing_dictionary(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw Error(Errc::not_found, "there is no pronouncing dictionary here", ErrorPosition::of(path),
                "reinstall pocketsphinx-en-us (scripts/bootstrap)");
  PronouncingDictionary d;
  std::istringstream in(read_file(path));
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    std::istringstream fields(line);
    std::string word;
    if (!(fields >> word)) continue;
    // "word(2)" is the word's second pronunciation.
    if (const std::size_t paren = word.find('('); paren != std::string::npos && paren > 0)
      word.resize(paren);
    Phones phones;
    for (std::string p; fields >> p;) phones.push_back(p);
    if (phones.empty()) {
      ErrorPosition where = ErrorPosition::of(path);
      where.line = line_number;
      throw Error(Errc::format_error, "the entry \"" + word + "\" has no phones", where,
                  "give every word its phones, or reinstall pocketsphinx-en-us");
    }
    d.add(word, std::move(phones));
  }
  for (const auto& [word, phones] : kReducedForms) {
    Phones p;
    std::istringstream fields(phones);
    for (std::string ph; fields >> ph;) p.push_back(ph);
    d.add(word, std::move(p));
  }
  return d;
}

}  // namespace swh::align
