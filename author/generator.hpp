// The run-time generator (paper, section 3.3.1): for an application context, the lattice of
// phrase sequences the character may say — every complete path of the network whose edges'
// conditions all hold. swh_synth calls this before unit selection.
//
//   Generator generator(compile_network(load_grammar("tutor.grammar")));
//   Lattice lattice = generator.lattice(Context::parse(R"({"type": "action-error", ...})"));
//   lattice.count();                  // utterances valid in the context
//   lattice.sample(rng);              // one of them, uniformly at random
//   if (lattice.empty()) lattice.explain();  // the closest paths and the conditions they fail
#pragma once

#include <functional>
#include <random>
#include <vector>

#include "author/context.hpp"
#include "author/network.hpp"
#include "author/path_count.hpp"

namespace swh::author {

// A path of the network: edge indices from start to final.
using Path = std::vector<int>;

struct ClosePath {
  Path edges;
  std::vector<int> failed_conditions;  // indices into Network::conditions, each once
};

class Lattice {
 public:
  const Network& network() const { return *network_; }
  bool empty() const { return count().is_zero(); }
  const BigCount& count() const { return paths_[static_cast<std::size_t>(network_->start)]; }
  // The edge is allowed and lies on some complete allowed path.
  bool contains(int edge) const { return on_path_[static_cast<std::size_t>(edge)] != 0; }
  bool condition_holds(int condition) const {
    return holds_[static_cast<std::size_t>(condition)] != 0;
  }

  // The index-th valid path, in the order of the edges (index < count()).
  Path path_at(BigCount index) const;
  // A valid path drawn uniformly at random.
  Path sample(std::mt19937_64& rng) const;
  // Calls visit for each valid path in index order until it returns false or `limit` paths.
  void for_each(std::size_t limit, const std::function<bool(const Path&)>& visit) const;
  // Up to `how_many` complete paths that fail the fewest conditions, with those conditions.
  // Meant for an empty lattice; on a non-empty one the closest paths fail nothing.
  std::vector<ClosePath> explain(std::size_t how_many = 3) const;

 private:
  friend class Generator;
  const Network* network_ = nullptr;
  std::vector<char> holds_;      // per network condition
  std::vector<char> allowed_;    // per edge: all its conditions hold
  std::vector<char> on_path_;    // per edge: allowed and on a complete allowed path
  std::vector<BigCount> paths_;  // per state: allowed paths to final
};

class Generator {
 public:
  explicit Generator(Network network);
  const Network& network() const { return network_; }
  // The lattice borrows the generator's network: keep the generator alive while it is used.
  Lattice lattice(const Context& context) const;
  // Every complete path, as if every condition held: what the script and database range over.
  Lattice unconstrained() const;

 private:
  Lattice build(std::vector<char> holds) const;
  Network network_;
};

// "on that run | you still were too quick | to grab the board"
std::string path_text(const Network& network, const Path& path, std::string_view separator = " | ");

}  // namespace swh::author
