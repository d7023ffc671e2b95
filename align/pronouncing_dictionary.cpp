// Reading cmudict-en-us.dict.
#include "align/pronouncing_dictionary.hpp"

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <limits>
#include <sstream>

#include "core/file.hpp"
#include "swh/error.hpp"

namespace swh::align {
namespace {

// Said so in read speech, and not in CMUdict ("had your" as "hadjer"); "hmm" with a vowel,
// which most speakers give it.
const std::pair<const char*, const char*> kReducedForms[] = {
    {"your", "Y ER"}, {"you", "Y AH"}, {"and", "AH N"}, {"them", "AH M"}, {"hmm", "HH AH M"}};

// How alike two CMU phones sound, for finding words near what a phone loop heard (which
// confuses phones of a kind far more often than others): the same 0; two vowels, or two
// consonants made the same way, ½; else 1. A phone is coded as its place in the CMU set, and
// its kind found from the code, so that the distance compares no strings.
struct PhoneKind {
  const char* phone;
  int kind;  // 0 vowels, 1 stops, 2 fricatives and affricates, 3 nasals, 4 liquids and glides
};
constexpr PhoneKind kPhoneKinds[] = {
    {"AA", 0}, {"AE", 0}, {"AH", 0}, {"AO", 0}, {"AW", 0}, {"AY", 0}, {"EH", 0}, {"ER", 0},
    {"EY", 0}, {"IH", 0}, {"IY", 0}, {"OW", 0}, {"OY", 0}, {"UH", 0}, {"UW", 0}, {"P", 1},
    {"B", 1},  {"T", 1},  {"D", 1},  {"K", 1},  {"G", 1},  {"CH", 2}, {"JH", 2}, {"F", 2},
    {"V", 2},  {"TH", 2}, {"DH", 2}, {"S", 2},  {"Z", 2},  {"SH", 2}, {"ZH", 2}, {"HH", 2},
    {"M", 3},  {"N", 3},  {"NG", 3}, {"L", 4},  {"R", 4},  {"W", 4},  {"Y", 4}};
constexpr std::uint16_t kOtherPhone = std::size(kPhoneKinds);  // a phone outside the CMU set

std::uint16_t phone_code(const std::string& p) {
  for (std::uint16_t code = 0; code < kOtherPhone; ++code)
    if (p == kPhoneKinds[code].phone) return code;
  return kOtherPhone;
}

double substitution_cost(std::uint16_t a, std::uint16_t b) {
  if (a == b && a != kOtherPhone) return 0;
  if (a == kOtherPhone || b == kOtherPhone) return 1;
  return kPhoneKinds[a].kind == kPhoneKinds[b].kind ? 0.5 : 1;
}

}  // namespace

const std::vector<Phones>& PronouncingDictionary::pronunciations(const std::string& word) const {
  static const std::vector<Phones> none;
  const auto found = entries_.find(word);
  return found == entries_.end() ? none : found->second.phones;
}

void PronouncingDictionary::add(const std::string& word, Phones phones) {
  Entry& known = entries_[word];
  for (const Phones& p : known.phones)
    if (p == phones) return;
  std::vector<std::uint16_t> codes;
  for (const std::string& p : phones) codes.push_back(phone_code(p));
  known.codes.push_back(std::move(codes));
  known.phones.push_back(std::move(phones));
}

std::vector<std::string> PronouncingDictionary::nearest(const Phones& heard,
                                                        std::size_t count) const {
  std::vector<std::uint16_t> target;
  for (const std::string& p : heard) target.push_back(phone_code(p));
  std::vector<std::pair<double, const std::string*>> ranked;
  std::vector<double> row(target.size() + 1), next(target.size() + 1);
  for (const auto& [word, entry] : entries_) {
    double best = std::numeric_limits<double>::infinity();
    for (const std::vector<std::uint16_t>& p : entry.codes) {
      // Too different in length to be near: not worth the table.
      if (p.size() + 3 < target.size() || target.size() + 3 < p.size()) continue;
      for (std::size_t j = 0; j <= target.size(); ++j) row[j] = static_cast<double>(j);
      for (std::size_t i = 1; i <= p.size(); ++i) {
        next[0] = static_cast<double>(i);
        for (std::size_t j = 1; j <= target.size(); ++j)
          next[j] = std::min({row[j] + 1, next[j - 1] + 1,
                              row[j - 1] + substitution_cost(p[i - 1], target[j - 1])});
        row.swap(next);
      }
      best = std::min(best, row[target.size()]);
    }
    if (best < std::numeric_limits<double>::infinity()) ranked.push_back({best, &word});
  }
  const std::size_t kept = std::min(count, ranked.size());
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(kept),
                    ranked.end(), [](const auto& x, const auto& y) {
                      return x.first < y.first || (x.first == y.first && *x.second < *y.second);
                    });
  std::vector<std::string> out;
  for (std::size_t k = 0; k < kept; ++k) out.push_back(*ranked[k].second);
  return out;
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
