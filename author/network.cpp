// The phrasal network's own queries (its compiler: author/network_compiler.cpp).
#include "author/network.hpp"

#include <algorithm>

namespace swh::author {

std::string Edge::text() const {
  std::string joined;
  for (const std::string& w : words) {
    if (!joined.empty()) joined += ' ';
    joined += w;
  }
  return joined;
}

std::string Network::condition_text(const Edge& edge) const {
  if (edge.conditions.empty()) return "true";
  std::string text;
  for (int c : edge.conditions) {
    if (!text.empty()) text += " and ";
    const NetworkCondition& condition = conditions[static_cast<std::size_t>(c)];
    bool compound = condition.text.find(" or ") != std::string::npos;
    text += compound && edge.conditions.size() > 1 ? "(" + condition.text + ")" : condition.text;
  }
  return text;
}

std::size_t Network::phrase_count() const {
  return static_cast<std::size_t>(
      std::count_if(edges.begin(), edges.end(), [](const Edge& e) { return !e.empty(); }));
}

int Network::find_edge(const std::string& id) const {
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (edges[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

void index_states(Network& network) {
  network.out_edges.assign(static_cast<std::size_t>(network.state_count), {});
  network.in_edges.assign(static_cast<std::size_t>(network.state_count), {});
  for (std::size_t i = 0; i < network.edges.size(); ++i) {
    network.out_edges[static_cast<std::size_t>(network.edges[i].from)].push_back(
        static_cast<int>(i));
    network.in_edges[static_cast<std::size_t>(network.edges[i].to)].push_back(static_cast<int>(i));
  }
}

}  // namespace swh::author
