// Grammar → word automaton → phrase edges → contracted, merged phrasal network.
#include "author/network.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include "core/sha256.hpp"
#include "core/text.hpp"

namespace swh::author {
namespace {

// ---- Stage 1: the word automaton -------------------------------------------------------------

struct Transition {
  enum class Kind { word, pause, epsilon };
  int from, to;
  Kind kind;
  const std::string* word;  // for Kind::word
  int chain;                // the productions it comes from (see Automaton::chains); -1 when
                            // structural (the wiring of a nonterminal's entry and exit)
};

class Automaton {
 public:
  explicit Automaton(const Grammar& grammar) : grammar_(grammar) {
    start = new_state();
    final = expand(grammar.start, start, -1);
  }

  int start, final;
  std::vector<Transition> transitions;
  std::vector<std::pair<int, int>> chains;  // (production, parent chain or -1)
  int state_count = 0;

  // The productions of a chain, innermost last.
  std::vector<int> productions_of(int chain) const {
    std::vector<int> productions;
    for (; chain >= 0; chain = chains[static_cast<std::size_t>(chain)].second) {
      productions.push_back(chains[static_cast<std::size_t>(chain)].first);
    }
    return productions;
  }

 private:
  int new_state() { return state_count++; }

  void add(int from, int to, Transition::Kind kind, const std::string* word, int chain) {
    transitions.push_back({from, to, kind, word, chain});
  }

  int expand(int nonterminal, int entry, int parent) {
    int exit = new_state();
    for (int id : grammar_.alternatives[static_cast<std::size_t>(nonterminal)]) {
      const Production& p = grammar_.productions[static_cast<std::size_t>(id)];
      chains.push_back({id, parent});
      int chain = static_cast<int>(chains.size()) - 1;
      if (p.empty()) {
        add(entry, exit, Transition::Kind::epsilon, nullptr, chain);
        continue;
      }
      int current = entry;
      for (const Symbol& symbol : p.rhs) {
        if (symbol.kind == Symbol::Kind::nonterminal) {
          current = expand(symbol.nonterminal, current, chain);
          continue;
        }
        int next = new_state();
        add(current, next,
            symbol.kind == Symbol::Kind::word ? Transition::Kind::word : Transition::Kind::pause,
            &symbol.text, chain);
        current = next;
      }
      add(current, exit, Transition::Kind::epsilon, nullptr, -1);
    }
    return exit;
  }

  const Grammar& grammar_;
};

// Kahn's algorithm, smallest state first among the ready ones, so the order is deterministic.
std::vector<int> topological_order(int state_count, const std::vector<std::pair<int, int>>& arcs) {
  std::vector<int> in_degree(static_cast<std::size_t>(state_count), 0);
  std::vector<std::vector<int>> out(static_cast<std::size_t>(state_count));
  for (auto [from, to] : arcs) {
    ++in_degree[static_cast<std::size_t>(to)];
    out[static_cast<std::size_t>(from)].push_back(to);
  }
  std::set<int> ready;
  for (int s = 0; s < state_count; ++s) {
    if (in_degree[static_cast<std::size_t>(s)] == 0) ready.insert(s);
  }
  std::vector<int> order;
  while (!ready.empty()) {
    int s = *ready.begin();
    ready.erase(ready.begin());
    order.push_back(s);
    for (int next : out[static_cast<std::size_t>(s)]) {
      if (--in_degree[static_cast<std::size_t>(next)] == 0) ready.insert(next);
    }
  }
  return order;
}

// ---- Stage 2: phrase edges between boundaries -------------------------------------------------

struct ProtoEdge {
  int from, to;  // states of the automaton, later of the network
  std::vector<std::string> words;
  std::set<std::string> conditions;  // canonical texts
  std::set<std::string> functions;
  bool alive = true;

  bool empty() const { return words.empty(); }
  std::string label() const {
    std::string key;
    for (const std::string& w : words) key += w + ' ';
    key += '\x1f';
    for (const std::string& c : conditions) key += c + '\x1e';
    key += '\x1f';
    for (const std::string& f : functions) key += f + ',';
    return key;
  }
};

class PhraseCollector {
 public:
  PhraseCollector(const Grammar& grammar, const Automaton& automaton,
                  std::map<std::string, int>& condition_lines)
      : grammar_(grammar), automaton_(automaton), condition_lines_(condition_lines) {
    out_.resize(static_cast<std::size_t>(automaton.state_count));
    for (std::size_t i = 0; i < automaton.transitions.size(); ++i) {
      out_[static_cast<std::size_t>(automaton.transitions[i].from)].push_back(static_cast<int>(i));
    }
    find_boundaries();
    for (int s = 0; s < automaton.state_count; ++s) {
      if (boundary_[static_cast<std::size_t>(s)]) walk_from(s);
    }
  }

  std::vector<ProtoEdge> edges;
  const std::vector<bool>& boundaries() const { return boundary_; }

 private:
  // A boundary is reached, on every path, right after a break or the start, with only empty
  // transitions since.
  void find_boundaries() {
    std::vector<std::pair<int, int>> arcs;
    std::vector<std::vector<int>> in(static_cast<std::size_t>(automaton_.state_count));
    for (std::size_t i = 0; i < automaton_.transitions.size(); ++i) {
      const Transition& t = automaton_.transitions[i];
      arcs.push_back({t.from, t.to});
      in[static_cast<std::size_t>(t.to)].push_back(static_cast<int>(i));
    }
    boundary_.assign(static_cast<std::size_t>(automaton_.state_count), false);
    for (int s : topological_order(automaton_.state_count, arcs)) {
      const std::vector<int>& incoming = in[static_cast<std::size_t>(s)];
      bool at_boundary =
          s == automaton_.start ||
          (!incoming.empty() && std::all_of(incoming.begin(), incoming.end(), [&](int i) {
            const Transition& t = automaton_.transitions[static_cast<std::size_t>(i)];
            return t.kind == Transition::Kind::pause ||
                   (t.kind == Transition::Kind::epsilon &&
                    boundary_[static_cast<std::size_t>(t.from)]);
          }));
      boundary_[static_cast<std::size_t>(s)] = at_boundary;
    }
    boundary_[static_cast<std::size_t>(automaton_.final)] = true;  // the implicit final break
  }

  void walk_from(int state) {
    origin_ = state;
    walk(state);
  }

  void walk(int state) {
    for (int index : out_[static_cast<std::size_t>(state)]) {
      const Transition& t = automaton_.transitions[static_cast<std::size_t>(index)];
      if (t.kind == Transition::Kind::word) words_.push_back(t.word);
      if (t.chain >= 0) chains_.push_back(t.chain);
      if (boundary_[static_cast<std::size_t>(t.to)]) {
        emit(t.to);
      } else {
        walk(t.to);
      }
      if (t.chain >= 0) chains_.pop_back();
      if (t.kind == Transition::Kind::word) words_.pop_back();
    }
  }

  void emit(int to) {
    ProtoEdge edge;
    edge.from = origin_;
    edge.to = to;
    for (const std::string* w : words_) edge.words.push_back(*w);
    std::set<int> productions;
    for (int chain : chains_) {
      for (int p : automaton_.productions_of(chain)) productions.insert(p);
    }
    for (int id : productions) {
      const Production& p = grammar_.productions[static_cast<std::size_t>(id)];
      if (p.condition) {
        std::string text = p.condition->to_string();
        edge.conditions.insert(text);
        auto [it, fresh] = condition_lines_.emplace(text, p.line);
        if (!fresh) it->second = std::min(it->second, p.line);
      }
      // Nothing is said on an empty edge, so it serves no function (grammar.md).
      if (!edge.words.empty()) edge.functions.insert(p.functions.begin(), p.functions.end());
    }
    edges.push_back(std::move(edge));
  }

  const Grammar& grammar_;
  const Automaton& automaton_;
  std::map<std::string, int>& condition_lines_;
  std::vector<std::vector<int>> out_;
  std::vector<bool> boundary_;
  int origin_ = 0;
  std::vector<const std::string*> words_;
  std::vector<int> chains_;
};

// ---- Stage 3: contraction and merging ---------------------------------------------------------

class Graph {
 public:
  Graph(int state_count, std::vector<ProtoEdge> edges, int start, int final)
      : edges_(std::move(edges)), start_(start), final_(final) {
    parent_.resize(static_cast<std::size_t>(state_count));
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  int find(int s) {
    while (parent_[static_cast<std::size_t>(s)] != s) {
      parent_[static_cast<std::size_t>(s)] =
          parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(s)])];
      s = parent_[static_cast<std::size_t>(s)];
    }
    return s;
  }

  // Merges `from` into `into`. The start and final states keep their roles: they are looked
  // up through find() like every other state.
  void merge(int from, int into) {
    from = find(from);
    into = find(into);
    if (from != into) parent_[static_cast<std::size_t>(from)] = into;
  }

  void normalise() {
    std::set<std::string> seen;
    for (ProtoEdge& e : edges_) {
      if (!e.alive) continue;
      e.from = find(e.from);
      e.to = find(e.to);
      if (!seen.insert(std::to_string(e.from) + ">" + std::to_string(e.to) + ">" + e.label())
               .second) {
        e.alive = false;  // a parallel duplicate: the same phrase between the same states
      }
    }
  }

  // Removes empty, unconditioned edges where that loses no path: when the edge is the only way
  // out of its source, or the only way into its target.
  bool contract_one() {
    normalise();
    std::map<int, int> out_degree, in_degree;
    for (const ProtoEdge& e : edges_) {
      if (!e.alive) continue;
      ++out_degree[e.from];
      ++in_degree[e.to];
    }
    for (ProtoEdge& e : edges_) {
      if (!e.alive || !e.empty() || !e.conditions.empty() || e.from == e.to) continue;
      if (out_degree[e.from] == 1) {
        e.alive = false;
        merge(e.from, e.to);
        return true;
      }
      if (in_degree[e.to] == 1) {
        e.alive = false;
        merge(e.to, e.from);
        return true;
      }
    }
    return false;
  }

  // Merges states whose outgoing (or incoming) edges are the same phrases to (from) the same
  // states. Such states can never reach each other, so merging keeps the graph acyclic and
  // every path's phrases.
  bool merge_equivalent(bool by_future) {
    normalise();
    std::map<int, std::vector<std::string>> signature;
    for (const ProtoEdge& e : edges_) {
      if (!e.alive) continue;
      int state = by_future ? e.from : e.to;
      int other = by_future ? e.to : e.from;
      signature[state].push_back(e.label() + "@" + std::to_string(other));
    }
    std::map<std::vector<std::string>, int> representative;
    bool merged = false;
    for (auto& [state, edges] : signature) {
      std::sort(edges.begin(), edges.end());
      auto [it, fresh] = representative.emplace(edges, state);
      if (!fresh) {
        merge(state, it->second);
        merged = true;
      }
    }
    return merged;
  }

  std::vector<ProtoEdge>& edges() { return edges_; }
  int start() { return find(start_); }
  int final() { return find(final_); }

 private:
  std::vector<ProtoEdge> edges_;
  std::vector<int> parent_;
  int start_, final_;
};

std::string short_hash(char prefix, const std::string& content) {
  return prefix + sha256_hex(content).substr(0, 12);
}

}  // namespace

Network compile_network(const Grammar& grammar) {
  Automaton automaton(grammar);
  std::map<std::string, int> condition_lines;
  PhraseCollector collector(grammar, automaton, condition_lines);

  Graph graph(automaton.state_count, std::move(collector.edges), automaton.start, automaton.final);
  while (graph.contract_one()) {
  }
  for (bool changed = true; changed;) {
    changed = graph.merge_equivalent(true);
    changed = graph.merge_equivalent(false) || changed;
    while (graph.contract_one()) changed = true;
  }
  graph.normalise();

  // Keep the states on some complete path, numbered in topological order.
  std::vector<ProtoEdge*> alive;
  for (ProtoEdge& e : graph.edges()) {
    if (e.alive) alive.push_back(&e);
  }
  std::set<int> forward{graph.start()}, backward{graph.final()};
  for (bool grew = true; grew;) {
    grew = false;
    for (ProtoEdge* e : alive) {
      if (forward.contains(e->from) && forward.insert(e->to).second) grew = true;
      if (backward.contains(e->to) && backward.insert(e->from).second) grew = true;
    }
  }
  std::vector<ProtoEdge*> kept;
  std::set<int> states;
  for (ProtoEdge* e : alive) {
    if (forward.contains(e->from) && backward.contains(e->to)) {
      kept.push_back(e);
      states.insert(e->from);
      states.insert(e->to);
    }
  }
  states.insert(graph.start());
  states.insert(graph.final());
  std::map<int, int> dense;
  for (int s : states) dense.emplace(s, static_cast<int>(dense.size()));
  std::vector<std::pair<int, int>> arcs;
  for (ProtoEdge* e : kept) arcs.push_back({dense[e->from], dense[e->to]});
  std::vector<int> order = topological_order(static_cast<int>(dense.size()), arcs);
  std::vector<int> rank(order.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    rank[static_cast<std::size_t>(order[i])] = static_cast<int>(i);

  Network network;
  network.source = grammar.source;
  network.state_count = static_cast<int>(dense.size());
  network.start = rank[static_cast<std::size_t>(dense[graph.start()])];
  network.final = rank[static_cast<std::size_t>(dense[graph.final()])];
  std::map<std::string, int> condition_index;
  for (const auto& [text, line] : condition_lines) {
    condition_index.emplace(text, static_cast<int>(network.conditions.size()));
    ErrorPosition where;
    network.conditions.push_back({Condition::parse(text, where), text, line});
  }
  for (ProtoEdge* e : kept) {
    Edge edge;
    edge.from = rank[static_cast<std::size_t>(dense[e->from])];
    edge.to = rank[static_cast<std::size_t>(dense[e->to])];
    edge.words = e->words;
    for (const std::string& c : e->conditions) edge.conditions.push_back(condition_index[c]);
    edge.functions.assign(e->functions.begin(), e->functions.end());
    network.edges.push_back(std::move(edge));
  }
  std::sort(network.edges.begin(), network.edges.end(), [&](const Edge& a, const Edge& b) {
    return std::tuple(a.from, a.to, a.text(), network.condition_text(a)) <
           std::tuple(b.from, b.to, b.text(), network.condition_text(b));
  });

  std::map<std::string, int> occurrences;
  for (Edge& edge : network.edges) {
    std::string spoken;
    for (const std::string& w : edge.words) spoken += spoken_form(w) + ' ';
    std::string content = edge.text() + '\x1f' + network.condition_text(edge) + '\x1f';
    for (const std::string& f : edge.functions) content += f + ',';
    // The same phrase in two places of the network: later ones are told apart by their rank.
    int seen = occurrences[content]++;
    edge.id = short_hash('e', seen == 0 ? content : content + "#" + std::to_string(seen));
    edge.content_key = short_hash('c', spoken);
  }
  index_states(network);
  return network;
}

}  // namespace swh::author
