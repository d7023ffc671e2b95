// Spelling out numbers and abbreviations for alignment.
#include "align/normalise.hpp"

#include "align/script_words.hpp"

#include <algorithm>
#include <cctype>
#include <map>

namespace swh::align {
namespace {

const char* const kOnes[] = {"zero",    "one",     "two",       "three",    "four",
                             "five",    "six",     "seven",     "eight",    "nine",
                             "ten",     "eleven",  "twelve",    "thirteen", "fourteen",
                             "fifteen", "sixteen", "seventeen", "eighteen", "nineteen"};
const char* const kTens[] = {"",      "",      "twenty",  "thirty", "forty",
                             "fifty", "sixty", "seventy", "eighty", "ninety"};

// The ordinal of a cardinal's last word: "one" → "first", "twenty" → "twentieth".
std::string ordinal_of(const std::string& word) {
  static const std::map<std::string, std::string> irregular = {
      {"one", "first"},    {"two", "second"}, {"three", "third"},   {"five", "fifth"},
      {"eight", "eighth"}, {"nine", "ninth"}, {"twelve", "twelfth"}};
  if (auto it = irregular.find(word); it != irregular.end()) return it->second;
  if (word.ends_with("y")) return word.substr(0, word.size() - 1) + "ieth";
  return word + "th";
}

bool all_digits(std::string_view s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

void append(std::vector<std::string>& to, const std::vector<std::string>& words) {
  to.insert(to.end(), words.begin(), words.end());
}

// 1100–1999 and 2010–2099 are read as years ("nineteen ninety nine"), as a performer reads them.
std::vector<std::string> year_words(unsigned long long n) {
  std::vector<std::string> words = number_words(n / 100);
  unsigned long long rest = n % 100;
  if (rest == 0) {
    words.push_back("hundred");
  } else if (rest < 10) {
    words.push_back("oh");
    words.push_back(kOnes[rest]);
  } else {
    append(words, number_words(rest));
  }
  return words;
}

const std::map<std::string, std::vector<std::string>>& abbreviations() {
  static const std::map<std::string, std::vector<std::string>> table = {
      {"mr", {"mister"}},
      {"mrs", {"missus"}},
      {"ms", {"miz"}},
      {"dr", {"doctor"}},
      {"st", {"saint"}},
      {"jr", {"junior"}},
      {"sr", {"senior"}},
      {"prof", {"professor"}},
      {"vs", {"versus"}},
      {"etc", {"et", "cetera"}},
      {"approx", {"approximately"}},
      {"&", {"and"}},
      {"%", {"percent"}},
      {"ok", {"okay"}},
      {"tv", {"t", "v"}},
      {"usa", {"u", "s", "a"}},
      {"uk", {"u", "k"}},
      {"km", {"kilometers"}},
      {"kg", {"kilograms"}},
      {"cm", {"centimeters"}},
      {"mm", {"millimeters"}},
  };
  return table;
}

}  // namespace

std::vector<std::string> number_words(unsigned long long n) {
  if (n < 20) return {kOnes[n]};
  if (n < 100) {
    std::vector<std::string> words = {kTens[n / 10]};
    if (n % 10) words.push_back(kOnes[n % 10]);
    return words;
  }
  struct Scale {
    unsigned long long value;
    const char* name;
  };
  static const Scale scales[] = {{1000000000000ULL, "trillion"},
                                 {1000000000ULL, "billion"},
                                 {1000000ULL, "million"},
                                 {1000ULL, "thousand"},
                                 {100ULL, "hundred"}};
  for (const Scale& scale : scales) {
    if (n < scale.value) continue;
    std::vector<std::string> words = number_words(n / scale.value);
    words.push_back(scale.name);
    if (n % scale.value) append(words, number_words(n % scale.value));
    return words;
  }
  return {};
}

std::vector<std::string> spoken_words(std::string_view token) {
  std::string t(token);
  if (auto it = abbreviations().find(t); it != abbreviations().end()) return it->second;
  // Money and percentages: "$5" → five dollars, "20%" → twenty percent.
  if (t.size() > 1 && t.front() == '$' && all_digits(t.substr(1))) {
    std::vector<std::string> words = number_words(std::stoull(t.substr(1)));
    words.push_back(t == "$1" ? "dollar" : "dollars");
    return words;
  }
  if (t.size() > 1 && t.back() == '%' && all_digits(t.substr(0, t.size() - 1))) {
    std::vector<std::string> words = number_words(std::stoull(t.substr(0, t.size() - 1)));
    words.push_back("percent");
    return words;
  }
  // Ordinals: 1st 2nd 3rd 4th 21st.
  for (const char* suffix : {"st", "nd", "rd", "th"}) {
    if (t.size() > 2 && t.ends_with(suffix) && all_digits(t.substr(0, t.size() - 2)) &&
        t.size() <= 20) {
      std::vector<std::string> words = number_words(std::stoull(t.substr(0, t.size() - 2)));
      words.back() = ordinal_of(words.back());
      return words;
    }
  }
  // Decades: 1990s, 80s.
  if (t.size() > 2 && t.back() == 's' && all_digits(t.substr(0, t.size() - 1)) && t.size() <= 6) {
    unsigned long long n = std::stoull(t.substr(0, t.size() - 1));
    std::vector<std::string> words = n >= 1100 && n < 2000 ? year_words(n) : number_words(n);
    std::string& last = words.back();
    last = last.ends_with("y") ? last.substr(0, last.size() - 1) + "ies" : last + "s";
    return words;
  }
  if (all_digits(t) && t.size() <= 18) {
    unsigned long long n = std::stoull(t);
    if (t.size() == 4 && ((n >= 1100 && n < 2000) || (n >= 2010 && n < 2100))) return year_words(n);
    return number_words(n);
  }
  // Digits with a decimal point: "3.5" → three point five.
  if (std::size_t dot = t.find('.'); dot != std::string::npos && dot > 0 &&
                                     all_digits(t.substr(0, dot)) &&
                                     all_digits(t.substr(dot + 1)) && t.size() <= 18) {
    std::vector<std::string> words = number_words(std::stoull(t.substr(0, dot)));
    words.push_back("point");
    for (char c : t.substr(dot + 1)) words.push_back(kOnes[c - '0']);
    return words;
  }
  return {t};
}

std::vector<AlignedToken> alignment_tokens(std::string_view text) {
  std::vector<AlignedToken> tokens;
  std::vector<ScriptWord> written = split_script_words(text);
  for (std::size_t i = 0; i < written.size(); ++i) {
    for (std::string& word : spoken_words(written[i].token))
      tokens.push_back({std::move(word), written[i].display, i});
  }
  return tokens;
}

}  // namespace swh::align
