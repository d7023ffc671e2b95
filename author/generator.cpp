// Lattice construction, counting, ranking, sampling and failure explanation.
#include "author/generator.hpp"

#include <algorithm>
#include <limits>
#include <set>

namespace swh::author {

Generator::Generator(Network network) : network_(std::move(network)) {}

Lattice Generator::lattice(const Context& context) const {
  std::vector<char> holds(network_.conditions.size());
  for (std::size_t c = 0; c < network_.conditions.size(); ++c) {
    holds[c] = network_.conditions[c].condition.evaluate(context) ? 1 : 0;
  }
  return build(std::move(holds));
}

Lattice Generator::unconstrained() const {
  return build(std::vector<char>(network_.conditions.size(), 1));
}

Lattice Generator::build(std::vector<char> holds) const {
  Lattice lattice;
  lattice.network_ = &network_;
  lattice.holds_ = std::move(holds);
  lattice.allowed_.resize(network_.edges.size());
  for (std::size_t e = 0; e < network_.edges.size(); ++e) {
    const Edge& edge = network_.edges[e];
    lattice.allowed_[e] = std::all_of(edge.conditions.begin(), edge.conditions.end(), [&](int c) {
      return lattice.holds_[static_cast<std::size_t>(c)] != 0;
    });
  }
  lattice.paths_ = paths_to_final(network_, lattice.allowed_);
  // An allowed edge is on a complete path if its source is reachable from the start through
  // allowed edges and its target still reaches the final state.
  std::vector<char> reached(static_cast<std::size_t>(network_.state_count), 0);
  reached[static_cast<std::size_t>(network_.start)] = 1;
  lattice.on_path_.assign(network_.edges.size(), 0);
  for (int s = 0; s < network_.state_count; ++s) {
    if (!reached[static_cast<std::size_t>(s)]) continue;
    for (int e : network_.out_edges[static_cast<std::size_t>(s)]) {
      const Edge& edge = network_.edges[static_cast<std::size_t>(e)];
      if (!lattice.allowed_[static_cast<std::size_t>(e)] ||
          lattice.paths_[static_cast<std::size_t>(edge.to)].is_zero()) {
        continue;
      }
      lattice.on_path_[static_cast<std::size_t>(e)] = 1;
      reached[static_cast<std::size_t>(edge.to)] = 1;
    }
  }
  return lattice;
}

Path Lattice::path_at(BigCount index) const {
  Path path;
  int state = network_->start;
  while (state != network_->final) {
    bool moved = false;
    for (int e : network_->out_edges[static_cast<std::size_t>(state)]) {
      if (!on_path_[static_cast<std::size_t>(e)]) continue;
      const BigCount& below =
          paths_[static_cast<std::size_t>(network_->edges[static_cast<std::size_t>(e)].to)];
      if (index < below) {
        path.push_back(e);
        state = network_->edges[static_cast<std::size_t>(e)].to;
        moved = true;
        break;
      }
      index -= below;
    }
    if (!moved) return {};  // index out of range
  }
  return path;
}

Path Lattice::sample(std::mt19937_64& rng) const {
  if (empty()) return {};
  return path_at(count().random_below(rng));
}

void Lattice::for_each(std::size_t limit, const std::function<bool(const Path&)>& visit) const {
  if (empty() || limit == 0) return;
  // Depth-first over allowed edges, in the same order as path_at.
  Path path;
  std::vector<std::size_t> next_choice{0};
  std::size_t visited = 0;
  int state = network_->start;
  while (true) {
    if (state == network_->final) {
      if (!visit(path) || ++visited >= limit) return;
    }
    const std::vector<int>& out = network_->out_edges[static_cast<std::size_t>(state)];
    std::size_t& choice = next_choice.back();
    while (choice < out.size() && !on_path_[static_cast<std::size_t>(out[choice])]) ++choice;
    if (state != network_->final && choice < out.size()) {
      int e = out[choice++];
      path.push_back(e);
      state = network_->edges[static_cast<std::size_t>(e)].to;
      next_choice.push_back(0);
      continue;
    }
    if (path.empty()) return;
    next_choice.pop_back();
    state = network_->edges[static_cast<std::size_t>(path.back())].from;
    path.pop_back();
  }
}

std::vector<ClosePath> Lattice::explain(std::size_t how_many) const {
  const Network& n = *network_;
  auto failures = [&](int e) {
    int count = 0;
    for (int c : n.edges[static_cast<std::size_t>(e)].conditions)
      count += holds_[static_cast<std::size_t>(c)] ? 0 : 1;
    return count;
  };
  constexpr int kUnreachable = std::numeric_limits<int>::max() / 4;
  std::size_t states = static_cast<std::size_t>(n.state_count);
  // Fewest failed conditions from the start to each state, and from each state to the end.
  std::vector<int> to_state(states, kUnreachable), to_final(states, kUnreachable);
  std::vector<int> best_in(states, -1), best_out(states, -1);
  to_state[static_cast<std::size_t>(n.start)] = 0;
  for (int s = 0; s < n.state_count; ++s) {
    for (int e : n.out_edges[static_cast<std::size_t>(s)]) {
      int t = n.edges[static_cast<std::size_t>(e)].to;
      int cost = to_state[static_cast<std::size_t>(s)] + failures(e);
      if (cost < to_state[static_cast<std::size_t>(t)]) {
        to_state[static_cast<std::size_t>(t)] = cost;
        best_in[static_cast<std::size_t>(t)] = e;
      }
    }
  }
  to_final[static_cast<std::size_t>(n.final)] = 0;
  for (int s = n.state_count - 1; s >= 0; --s) {
    for (int e : n.out_edges[static_cast<std::size_t>(s)]) {
      int t = n.edges[static_cast<std::size_t>(e)].to;
      int cost = to_final[static_cast<std::size_t>(t)] + failures(e);
      if (cost < to_final[static_cast<std::size_t>(s)]) {
        to_final[static_cast<std::size_t>(s)] = cost;
        best_out[static_cast<std::size_t>(s)] = e;
      }
    }
  }
  // The best complete path through each edge; the closest distinct ones win.
  std::vector<std::pair<int, int>> through;  // (cost, edge)
  for (std::size_t e = 0; e < n.edges.size(); ++e) {
    const Edge& edge = n.edges[e];
    int cost = to_state[static_cast<std::size_t>(edge.from)] + failures(static_cast<int>(e)) +
               to_final[static_cast<std::size_t>(edge.to)];
    if (cost < kUnreachable) through.push_back({cost, static_cast<int>(e)});
  }
  std::stable_sort(through.begin(), through.end());
  std::vector<ClosePath> closest;
  std::set<Path> seen;
  for (auto [cost, e] : through) {
    if (closest.size() >= how_many) break;
    Path path;
    for (int s = n.edges[static_cast<std::size_t>(e)].from; s != n.start;) {
      int in = best_in[static_cast<std::size_t>(s)];
      path.push_back(in);
      s = n.edges[static_cast<std::size_t>(in)].from;
    }
    std::reverse(path.begin(), path.end());
    path.push_back(e);
    for (int s = n.edges[static_cast<std::size_t>(e)].to; s != n.final;) {
      int out = best_out[static_cast<std::size_t>(s)];
      path.push_back(out);
      s = n.edges[static_cast<std::size_t>(out)].to;
    }
    if (!seen.insert(path).second) continue;
    ClosePath close{path, {}};
    std::set<int> failed;
    for (int edge : path) {
      for (int c : n.edges[static_cast<std::size_t>(edge)].conditions) {
        if (!holds_[static_cast<std::size_t>(c)] && failed.insert(c).second)
          close.failed_conditions.push_back(c);
      }
    }
    closest.push_back(std::move(close));
  }
  return closest;
}

std::string path_text(const Network& network, const Path& path, std::string_view separator) {
  std::string text;
  for (int e : path) {
    const Edge& edge = network.edges[static_cast<std::size_t>(e)];
    if (edge.empty()) continue;
    if (!text.empty()) text += separator;
    text += edge.text();
  }
  return text;
}

}  // namespace swh::author
