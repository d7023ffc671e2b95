// Random small non-recursive grammars and contexts, and a brute-force reading of them by direct
// derivation: the oracle against which the network compiler, the counts, the generator and the
// script writer are tested.
#pragma once

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "author/context.hpp"
#include "author/grammar.hpp"

namespace swh::author::testing {

// Nonterminal N<i> only uses N<j> with j > i, so there is no recursion.
inline std::string random_grammar_text(std::mt19937_64& rng, int nonterminals = 5) {
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); };
  const char* words[] = {"red", "blue", "cat", "runs", "now", "very", "the", "big"};
  std::string text;
  for (int i = 0; i < nonterminals; ++i) {
    int alternatives = 1 + pick(3);
    for (int a = 0; a < alternatives; ++a) {
      std::string lhs = i == 0 ? "Start" : "N" + std::to_string(i);
      text += lhs + " ->";
      int symbols = pick(4);
      if (symbols == 0 && (i == 0 || pick(2) == 0)) symbols = 1;
      for (int s = 0; s < symbols; ++s) {
        int kind = pick(6);
        if (kind <= 2 || i + 1 >= nonterminals) {
          text += std::string(" ") + words[pick(8)];
        } else if (kind == 3) {
          text += " %";
        } else {
          text += " N" + std::to_string(i + 1 + pick(nonterminals - i - 1));
        }
      }
      if (symbols == 0) text += " ε";
      text += "\n";
      if (pick(3) == 0)
        text += "  IF: f" + std::to_string(pick(3)) + "(cxt) = v" + std::to_string(pick(2)) + "\n";
      if (pick(3) == 0) text += "  AS: fn" + std::to_string(pick(3)) + "\n";
    }
  }
  // Nonterminals never defined above are words, which is fine: the grammar stays valid.
  return text;
}

inline Context random_context(std::mt19937_64& rng) {
  nlohmann::json features = nlohmann::json::object();
  for (int f = 0; f < 3; ++f) {
    std::uint64_t r = rng() % 3;
    if (r < 2) features["f" + std::to_string(f)] = "v" + std::to_string(r);
  }
  return Context::from_json(features);
}

// Every derivation of the grammar, as "phrase|phrase|..." (breaks split phrases, empty phrases
// dropped) with the set of productions it used.
struct Derivation {
  std::vector<std::string> tokens;  // words and "%"
  std::vector<int> productions;
};

inline std::vector<Derivation> derive(const Grammar& g, int nonterminal) {
  std::vector<Derivation> all;
  for (int id : g.alternatives[static_cast<std::size_t>(nonterminal)]) {
    std::vector<Derivation> partial{Derivation{{}, {id}}};
    for (const Symbol& s : g.productions[static_cast<std::size_t>(id)].rhs) {
      std::vector<Derivation> next;
      if (s.kind == Symbol::Kind::nonterminal) {
        std::vector<Derivation> inner = derive(g, s.nonterminal);
        for (const Derivation& p : partial) {
          for (const Derivation& d : inner) {
            Derivation joined = p;
            joined.tokens.insert(joined.tokens.end(), d.tokens.begin(), d.tokens.end());
            joined.productions.insert(joined.productions.end(), d.productions.begin(),
                                      d.productions.end());
            next.push_back(std::move(joined));
          }
        }
      } else {
        for (Derivation p : partial) {
          p.tokens.push_back(s.kind == Symbol::Kind::pause ? "%" : s.text);
          next.push_back(std::move(p));
        }
      }
      partial = std::move(next);
    }
    all.insert(all.end(), partial.begin(), partial.end());
  }
  return all;
}

inline std::string utterance_text(const std::vector<std::string>& tokens) {
  std::string text, phrase;
  auto flush = [&] {
    if (phrase.empty()) return;
    if (!text.empty()) text += " | ";
    text += phrase;
    phrase.clear();
  };
  for (const std::string& t : tokens) {
    if (t == "%") {
      flush();
    } else {
      phrase += (phrase.empty() ? "" : " ") + t;
    }
  }
  flush();
  return text;
}

// The utterances among `derivations` valid in the context (every production they use has its
// condition hold), or all of them without a context.
inline std::set<std::string> valid_utterances(const Grammar& g,
                                              const std::vector<Derivation>& derivations,
                                              const Context* cxt) {
  std::vector<char> holds(g.productions.size(), 1);
  for (std::size_t i = 0; i < g.productions.size(); ++i) {
    if (cxt && g.productions[i].condition) holds[i] = g.productions[i].condition->evaluate(*cxt);
  }
  std::set<std::string> texts;
  for (const Derivation& d : derivations) {
    bool valid = std::all_of(d.productions.begin(), d.productions.end(),
                             [&](int id) { return holds[static_cast<std::size_t>(id)] != 0; });
    if (valid) texts.insert(utterance_text(d.tokens));
  }
  return texts;
}

inline std::set<std::string> derived_utterances(const Grammar& g, const Context* cxt) {
  return valid_utterances(g, derive(g, g.start), cxt);
}

}  // namespace swh::author::testing
