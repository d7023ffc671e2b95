// Minimum flow with lower bounds, even spreading by cycle cancelling, and seeded decomposition.
#include "author/script.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "core/json_text.hpp"
#include "core/sha256.hpp"
#include "swh/error.hpp"

namespace swh::author {
namespace {

using Flow = std::vector<std::int64_t>;  // per edge

constexpr std::int64_t kInfinite = std::numeric_limits<std::int64_t>::max() / 4;

// One arc of the residual graph: along edge `edge` forwards (more flow) or backwards (less).
struct Arc {
  int edge;
  bool forward;
};

class FlowSolver {
 public:
  FlowSolver(const Network& network, int renditions) : n_(network) {
    lower_.resize(n_.edges.size());
    for (std::size_t e = 0; e < n_.edges.size(); ++e)
      lower_[e] = n_.edges[e].empty() ? 0 : renditions;
  }

  // Stage 1: the minimum flow meeting every lower bound.
  Flow minimum_flow() {
    Flow flow(n_.edges.size(), 0);
    for (std::size_t e = 0; e < n_.edges.size(); ++e) {
      if (lower_[e] > 0) add_path_through(static_cast<int>(e), lower_[e], flow);
    }
    // Reduce by the largest flow that can be sent from final back to start.
    while (true) {
      std::vector<Arc> path = residual_path(flow, n_.final, n_.start);
      if (path.empty()) break;
      std::int64_t amount = kInfinite;
      for (const Arc& a : path) {
        if (!a.forward)
          amount = std::min(amount, flow[static_cast<std::size_t>(a.edge)] -
                                        lower_[static_cast<std::size_t>(a.edge)]);
      }
      for (const Arc& a : path)
        flow[static_cast<std::size_t>(a.edge)] += a.forward ? amount : -amount;
    }
    return flow;
  }

  // The minimum cut of the last reduction: edges from the states final cannot reach back to,
  // into the ones it can. Every complete path crosses the cut once.
  std::vector<int> bottleneck(const Flow& flow) const {
    std::vector<char> reached = reachable(flow, n_.final);
    std::vector<int> cut;
    for (std::size_t e = 0; e < n_.edges.size(); ++e) {
      const Edge& edge = n_.edges[e];
      if (!reached[static_cast<std::size_t>(edge.from)] &&
          reached[static_cast<std::size_t>(edge.to)] && !edge.empty()) {
        cut.push_back(static_cast<int>(e));
      }
    }
    return cut;
  }

  // Stage 2: at the same value, cancel negative-cost cycles of the convex cost
  // Σ f² over phrases + M·f over empty edges, M larger than any path of squares can gain.
  void spread_evenly(Flow& flow) const {
    std::int64_t value = 0;
    for (int e : n_.out_edges[static_cast<std::size_t>(n_.start)])
      value += flow[static_cast<std::size_t>(e)];
    std::int64_t skip_cost = static_cast<std::int64_t>(n_.state_count) * (2 * value + 1) + 1;
    auto step_cost = [&](int e, bool up) {
      std::int64_t f = flow[static_cast<std::size_t>(e)];
      if (n_.edges[static_cast<std::size_t>(e)].empty()) return up ? skip_cost : -skip_cost;
      return up ? 2 * f + 1 : -(2 * f - 1);
    };
    std::size_t states = static_cast<std::size_t>(n_.state_count);
    while (true) {
      // Bellman-Ford from a virtual source joined to every state at distance 0.
      std::vector<std::int64_t> distance(states, 0);
      std::vector<Arc> via(states, Arc{-1, true});
      int changed_state = -1;
      // With the virtual source there are states + 1 vertices: a change in round states + 1
      // proves a negative cycle, and the predecessors of that state lead into it.
      for (std::size_t round = 0; round <= states; ++round) {
        changed_state = -1;
        for (std::size_t e = 0; e < n_.edges.size(); ++e) {
          const Edge& edge = n_.edges[e];
          int ei = static_cast<int>(e);
          auto relax = [&](int from, int to, bool forward) {
            std::int64_t d = distance[static_cast<std::size_t>(from)] + step_cost(ei, forward);
            if (d < distance[static_cast<std::size_t>(to)]) {
              distance[static_cast<std::size_t>(to)] = d;
              via[static_cast<std::size_t>(to)] = Arc{ei, forward};
              changed_state = to;
            }
          };
          relax(edge.from, edge.to, true);
          if (flow[e] > lower_[e]) relax(edge.to, edge.from, false);
        }
        if (changed_state < 0) return;  // no negative cycle: the spread is optimal
      }
      // Walk back far enough to be inside the cycle, then collect it.
      int s = changed_state;
      for (std::size_t i = 0; i <= states; ++i) s = tail(via[static_cast<std::size_t>(s)]);
      std::vector<Arc> cycle;
      int t = s;
      do {
        Arc a = via[static_cast<std::size_t>(t)];
        cycle.push_back(a);
        t = tail(a);
      } while (t != s);
      for (const Arc& a : cycle) flow[static_cast<std::size_t>(a.edge)] += a.forward ? 1 : -1;
    }
  }

 private:
  int tail(const Arc& a) const {
    const Edge& edge = n_.edges[static_cast<std::size_t>(a.edge)];
    return a.forward ? edge.from : edge.to;
  }

  void add_path_through(int edge, std::int64_t amount, Flow& flow) const {
    flow[static_cast<std::size_t>(edge)] += amount;
    // Every state lies on a complete path, so the first in- and out-edges lead to the ends.
    for (int s = n_.edges[static_cast<std::size_t>(edge)].from; s != n_.start;) {
      int in = n_.in_edges[static_cast<std::size_t>(s)].front();
      flow[static_cast<std::size_t>(in)] += amount;
      s = n_.edges[static_cast<std::size_t>(in)].from;
    }
    for (int s = n_.edges[static_cast<std::size_t>(edge)].to; s != n_.final;) {
      int out = n_.out_edges[static_cast<std::size_t>(s)].front();
      flow[static_cast<std::size_t>(out)] += amount;
      s = n_.edges[static_cast<std::size_t>(out)].to;
    }
  }

  // Residual arcs out of a state for reducing flow: any edge forwards, an edge with flow above
  // its lower bound backwards.
  template <typename Visit>
  void residual_arcs(const Flow& flow, int state, Visit visit) const {
    for (int e : n_.out_edges[static_cast<std::size_t>(state)])
      visit(Arc{e, true}, n_.edges[static_cast<std::size_t>(e)].to);
    for (int e : n_.in_edges[static_cast<std::size_t>(state)]) {
      if (flow[static_cast<std::size_t>(e)] > lower_[static_cast<std::size_t>(e)])
        visit(Arc{e, false}, n_.edges[static_cast<std::size_t>(e)].from);
    }
  }

  std::vector<Arc> residual_path(const Flow& flow, int from, int to) const {
    std::vector<Arc> via(static_cast<std::size_t>(n_.state_count), Arc{-1, true});
    std::vector<char> seen(static_cast<std::size_t>(n_.state_count), 0);
    std::deque<int> queue{from};
    seen[static_cast<std::size_t>(from)] = 1;
    while (!queue.empty() && !seen[static_cast<std::size_t>(to)]) {
      int s = queue.front();
      queue.pop_front();
      residual_arcs(flow, s, [&](Arc a, int next) {
        if (seen[static_cast<std::size_t>(next)]) return;
        seen[static_cast<std::size_t>(next)] = 1;
        via[static_cast<std::size_t>(next)] = a;
        queue.push_back(next);
      });
    }
    if (!seen[static_cast<std::size_t>(to)]) return {};
    std::vector<Arc> path;
    for (int s = to; s != from; s = tail(via[static_cast<std::size_t>(s)]))
      path.push_back(via[static_cast<std::size_t>(s)]);
    return path;
  }

  std::vector<char> reachable(const Flow& flow, int from) const {
    std::vector<char> seen(static_cast<std::size_t>(n_.state_count), 0);
    std::vector<int> todo{from};
    seen[static_cast<std::size_t>(from)] = 1;
    while (!todo.empty()) {
      int s = todo.back();
      todo.pop_back();
      residual_arcs(flow, s, [&](Arc, int next) {
        if (!seen[static_cast<std::size_t>(next)]) {
          seen[static_cast<std::size_t>(next)] = 1;
          todo.push_back(next);
        }
      });
    }
    return seen;
  }

  const Network& n_;
  std::vector<std::int64_t> lower_;
};

// Stage 3: each line follows edges with flow left. Among them it prefers the edge least often
// heard after the line's previous phrase, so that renditions of one phrase meet different
// neighbours, then the one with most flow left; remaining ties go to the seeded generator.
std::vector<Path> split_into_lines(const Network& n, Flow flow, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::int64_t lines = 0;
  for (int e : n.out_edges[static_cast<std::size_t>(n.start)])
    lines += flow[static_cast<std::size_t>(e)];
  std::map<std::pair<int, int>, int> pair_uses;  // (previous phrase or -1, edge)
  std::vector<Path> paths;
  for (std::int64_t i = 0; i < lines; ++i) {
    Path path;
    int previous = -1;
    for (int s = n.start; s != n.final;) {
      std::vector<int> best;
      std::pair<int, std::int64_t> best_score{0, 0};
      for (int e : n.out_edges[static_cast<std::size_t>(s)]) {
        std::int64_t left = flow[static_cast<std::size_t>(e)];
        if (left <= 0) continue;
        std::pair<int, std::int64_t> score{-pair_uses[{previous, e}], left};
        if (best.empty() || score > best_score) {
          best = {e};
          best_score = score;
        } else if (score == best_score) {
          best.push_back(e);
        }
      }
      int e = best[static_cast<std::size_t>(rng() % best.size())];
      --flow[static_cast<std::size_t>(e)];
      ++pair_uses[{previous, e}];
      path.push_back(e);
      if (!n.edges[static_cast<std::size_t>(e)].empty()) previous = e;
      s = n.edges[static_cast<std::size_t>(e)].to;
    }
    paths.push_back(std::move(path));
  }
  return paths;
}

// What a condition says about single features, when it is a conjunction of simple tests
// (f, not f, f = v, f != v); anything else says nothing checkable here.
struct FeatureTest {
  enum class Kind { truthy, falsy, equals, differs };
  std::string feature;
  Kind kind;
  std::string literal;
};

void collect_tests(const Condition& c, int node, std::vector<FeatureTest>& tests) {
  const Condition::Node& n = c.nodes()[static_cast<std::size_t>(node)];
  bool left_feature = n.left.kind == Operand::Kind::feature;
  bool right_feature = n.right.kind == Operand::Kind::feature;
  const Operand& feature = left_feature ? n.left : n.right;
  const Operand& literal = left_feature ? n.right : n.left;
  switch (n.op) {
    case Condition::Op::truthy:
      tests.push_back({n.left.text, FeatureTest::Kind::truthy, {}});
      break;
    case Condition::Op::equal:
    case Condition::Op::not_equal:
      if (left_feature != right_feature) {
        tests.push_back(
            {feature.text,
             n.op == Condition::Op::equal ? FeatureTest::Kind::equals : FeatureTest::Kind::differs,
             literal.text});
      }
      break;
    case Condition::Op::negate: {
      const Condition::Node& inner = c.nodes()[static_cast<std::size_t>(n.children[0])];
      if (inner.op == Condition::Op::truthy)
        tests.push_back({inner.left.text, FeatureTest::Kind::falsy, {}});
      break;
    }
    case Condition::Op::all_of:
      for (int child : n.children) collect_tests(c, child, tests);
      break;
    case Condition::Op::any_of:
      break;
  }
}

// Whether some context could satisfy every simple test at once: a feature cannot equal two
// values, equal a value it must differ from, or be falsy and equal a truthy literal.
bool satisfiable(const std::vector<FeatureTest>& tests) {
  for (std::size_t i = 0; i < tests.size(); ++i) {
    for (std::size_t j = i + 1; j < tests.size(); ++j) {
      const FeatureTest& a = tests[i];
      const FeatureTest& b = tests[j];
      if (a.feature != b.feature) continue;
      auto is = [&](FeatureTest::Kind x, FeatureTest::Kind y) {
        return (a.kind == x && b.kind == y) || (a.kind == y && b.kind == x);
      };
      using K = FeatureTest::Kind;
      if (is(K::truthy, K::falsy)) return false;
      if (a.kind == K::equals && b.kind == K::equals && a.literal != b.literal) return false;
      if (is(K::equals, K::differs) && a.literal == b.literal) return false;
      const FeatureTest& equal = a.kind == K::equals ? a : b;
      bool falsy_literal =
          equal.literal.empty() || equal.literal == "0" || equal.literal == "false";
      if (is(K::equals, K::falsy) && !falsy_literal) return false;
    }
  }
  return true;
}

class LineChecker {
 public:
  explicit LineChecker(const Network& n) : n_(n) {
    for (const NetworkCondition& c : n.conditions) {
      std::vector<FeatureTest> tests;
      collect_tests(c.condition, c.condition.root(), tests);
      tests_.push_back(std::move(tests));
    }
  }
  bool possible(const Path& path) const {
    std::vector<FeatureTest> all;
    for (int e : path) {
      for (int c : n_.edges[static_cast<std::size_t>(e)].conditions) {
        const std::vector<FeatureTest>& t = tests_[static_cast<std::size_t>(c)];
        all.insert(all.end(), t.begin(), t.end());
      }
    }
    return satisfiable(all);
  }

 private:
  const Network& n_;
  std::vector<std::vector<FeatureTest>> tests_;
};

// Lines that no context allows ("welcome back | shall we start a new run?" when the two halves
// test `returning` both ways) are awkward to perform. Exchanging the tails of two lines after a
// state both pass keeps every edge's count, so the script keeps its size and coverage; such
// exchanges are made while they leave fewer impossible lines, or as many and fewer repeats.
void make_lines_possible(const Network& n, std::vector<Path>& lines) {
  LineChecker checker(n);
  auto impossible = [&](const Path& p) { return checker.possible(p) ? 0 : 1; };
  auto repeats = [&](const std::vector<Path>& all) {
    std::set<Path> distinct(all.begin(), all.end());
    return all.size() - distinct.size();
  };
  for (int pass = 0; pass < 50; ++pass) {
    bool improved = false;
    for (std::size_t a = 0; a < lines.size(); ++a) {
      if (!impossible(lines[a])) continue;
      for (std::size_t b = 0; b < lines.size() && impossible(lines[a]); ++b) {
        if (a == b) continue;
        for (std::size_t i = 0; i + 1 < lines[a].size(); ++i) {
          int state = n.edges[static_cast<std::size_t>(lines[a][i])].to;
          for (std::size_t j = 0; j + 1 < lines[b].size(); ++j) {
            if (n.edges[static_cast<std::size_t>(lines[b][j])].to != state) continue;
            Path new_a(lines[a].begin(), lines[a].begin() + static_cast<std::ptrdiff_t>(i + 1));
            new_a.insert(new_a.end(), lines[b].begin() + static_cast<std::ptrdiff_t>(j + 1),
                         lines[b].end());
            Path new_b(lines[b].begin(), lines[b].begin() + static_cast<std::ptrdiff_t>(j + 1));
            new_b.insert(new_b.end(), lines[a].begin() + static_cast<std::ptrdiff_t>(i + 1),
                         lines[a].end());
            int before = impossible(lines[a]) + impossible(lines[b]);
            int after = impossible(new_a) + impossible(new_b);
            if (after > before) continue;
            std::vector<Path> trial = lines;
            trial[a] = new_a;
            trial[b] = new_b;
            if (after == before && repeats(trial) >= repeats(lines)) continue;
            lines = std::move(trial);
            improved = true;
            break;
          }
          if (!impossible(lines[a])) break;
        }
      }
    }
    if (!improved) return;
  }
}

std::string line_text(const Network& n, const Path& path) {
  return path_text(n, path, " | ");
}

}  // namespace

Script write_script(const Network& network, const ScriptOptions& options) {
  if (options.renditions < 1 || options.renditions > 1000) {
    throw Error(Errc::invalid_argument,
                "renditions must be from 1 to 1000, not " + std::to_string(options.renditions), {},
                "ask for e.g. --renditions 3");
  }
  Script script;
  script.options = options;
  script.recordings.assign(network.edges.size(), 0);
  if (network.phrase_count() == 0) return script;  // nothing to record

  FlowSolver solver(network, options.renditions);
  Flow flow = solver.minimum_flow();
  script.bottleneck = solver.bottleneck(flow);
  solver.spread_evenly(flow);
  script.recordings.assign(flow.begin(), flow.end());

  std::vector<Path> paths = split_into_lines(network, flow, options.seed);
  make_lines_possible(network, paths);
  LineChecker checker(network);
  std::map<std::string, int> seen;
  for (Path& path : paths) {
    ScriptLine line;
    line.number = static_cast<int>(script.lines.size()) + 1;
    std::string content;
    for (int e : path) content += network.edges[static_cast<std::size_t>(e)].id + ' ';
    int repeat = seen[content]++;
    line.id =
        "s" +
        sha256_hex(repeat == 0 ? content : content + "#" + std::to_string(repeat)).substr(0, 12);
    line.possible = checker.possible(path);
    line.edges = std::move(path);
    script.lines.push_back(std::move(line));
  }
  return script;
}

std::string script_text(const Network& network, const Script& script) {
  std::string text = "# Performer's script for " + network.source + ": " +
                     std::to_string(script.lines.size()) + " lines, " +
                     std::to_string(script.options.renditions) + " rendition(s) of each of " +
                     std::to_string(network.phrase_count()) + " phrases (seed " +
                     std::to_string(script.options.seed) + ").\n" +
                     "# Read each line as one utterance; '|' marks a prosodic break.\n";
  int width = static_cast<int>(std::to_string(script.lines.size()).size());
  for (const ScriptLine& line : script.lines) {
    std::string number = std::to_string(line.number);
    text += std::string(static_cast<std::size_t>(width) - number.size() + 2, ' ') + number + "  " +
            line_text(network, line.edges) + (line.possible ? "" : "   (*)") + "\n";
  }
  bool any_impossible = std::any_of(script.lines.begin(), script.lines.end(),
                                    [](const ScriptLine& l) { return !l.possible; });
  if (any_impossible) {
    text +=
        "# (*) no single context allows this line: it joins phrases whose conditions\n"
        "#     contradict; read it as a sequence of separate phrases.\n";
  }
  return text;
}

std::string script_json(const Network& network, const Script& script) {
  nlohmann::json lines = nlohmann::json::array();
  for (const ScriptLine& line : script.lines) {
    nlohmann::json phrases = nlohmann::json::array();
    for (int e : line.edges) {
      const Edge& edge = network.edges[static_cast<std::size_t>(e)];
      if (edge.empty()) continue;
      phrases.push_back({{"edge", edge.id}, {"words", edge.text()}, {"functions", edge.functions}});
    }
    lines.push_back({{"number", line.number},
                     {"id", line.id},
                     {"text", line_text(network, line.edges)},
                     {"possible", line.possible},
                     {"phrases", phrases}});
  }
  nlohmann::json edges = nlohmann::json::array();
  for (std::size_t e = 0; e < network.edges.size(); ++e) {
    const Edge& edge = network.edges[e];
    if (edge.empty()) continue;
    edges.push_back({{"id", edge.id},
                     {"words", edge.text()},
                     {"content_key", edge.content_key},
                     {"functions", edge.functions},
                     {"condition", network.condition_text(edge)},
                     {"recordings", script.recordings.empty() ? 0 : script.recordings[e]}});
  }
  nlohmann::json bottleneck = nlohmann::json::array();
  for (int e : script.bottleneck)
    bottleneck.push_back(network.edges[static_cast<std::size_t>(e)].id);
  nlohmann::json out = {{"grammar", network.source},
                        {"renditions", script.options.renditions},
                        {"seed", script.options.seed},
                        {"line_count", script.lines.size()},
                        {"bottleneck", bottleneck},
                        {"lines", lines},
                        {"edges", edges}};
  return json_text(out, 2) + "\n";
}

std::string script_csv(const Network& network, const Script& script) {
  auto quote = [](const std::string& field) {
    if (field.find_first_of(",\"\n") == std::string::npos) return field;
    std::string quoted = "\"";
    for (char c : field) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  };
  std::string csv = "line,line_id,phrase,edge_id,content_key,words\n";
  for (const ScriptLine& line : script.lines) {
    int phrase = 0;
    for (int e : line.edges) {
      const Edge& edge = network.edges[static_cast<std::size_t>(e)];
      if (edge.empty()) continue;
      csv += std::to_string(line.number) + "," + line.id + "," + std::to_string(++phrase) + "," +
             edge.id + "," + edge.content_key + "," + quote(edge.text()) + "\n";
    }
  }
  return csv;
}

}  // namespace swh::author
