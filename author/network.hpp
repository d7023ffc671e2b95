// The phrasal network of a grammar (paper, section 3.1; grammar.md, "Compilation"): a DAG from
// `start` to `final` whose every edge is one complete intonation phrase, carrying its words,
// the conjunction of the conditions of every production it draws on, and the union of their
// functions. Empty edges remain where a phrase may be skipped.
//
// Compilation, in stages:
//   1. inline the (non-recursive) grammar into a word automaton, each transition tagged with
//      the productions it comes from;
//   2. phrase boundaries are the states that every path reaches right after a break (or at the
//      start); each path between boundaries becomes one edge;
//   3. empty edges with no condition are contracted where that loses no path, and states with
//      identical futures (or pasts) are merged, giving the paper's Figure 4.
// Edge ids hash an edge's content (words, conditions, functions), so units recorded for an edge
// stay attached when unrelated parts of the grammar change.
#pragma once

#include <string>
#include <vector>

#include "author/condition.hpp"
#include "author/grammar.hpp"

namespace swh::author {

struct NetworkCondition {
  Condition condition;
  std::string text;  // canonical
  int line = 0;      // of the first production that states it
};

struct Edge {
  std::string id;                      // "e" + 12 hex digits of a SHA-256 of the content
  int from = 0, to = 0;                // states
  std::vector<std::string> words;      // as written in the grammar; empty for an empty edge
  std::vector<int> conditions;         // indices into Network::conditions; all must hold
  std::vector<std::string> functions;  // sorted; always empty for an empty edge
  std::string content_key;             // "c" + 12 hex digits: what it says, whatever its function

  bool empty() const { return words.empty(); }
  std::string text() const;  // the words joined by spaces
};

struct Network {
  std::string source;   // grammar file
  int state_count = 0;  // states are numbered in topological order
  int start = 0;
  int final = 0;
  std::vector<Edge> edges;  // sorted by (from, to, text)
  std::vector<NetworkCondition> conditions;
  std::vector<std::vector<int>> out_edges;  // per state, edge indices
  std::vector<std::vector<int>> in_edges;

  // The conjunction of an edge's conditions as text ("true" when it has none).
  std::string condition_text(const Edge& edge) const;
  std::size_t phrase_count() const;            // non-empty edges
  int find_edge(const std::string& id) const;  // -1 if absent
};

Network compile_network(const Grammar& grammar);  // author/network_compiler.cpp

// Fills out_edges and in_edges from the edges: for a network rebuilt from storage.
void index_states(Network& network);

}  // namespace swh::author
