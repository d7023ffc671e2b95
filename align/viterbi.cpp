// Viterbi over a phone network, frame by frame, with the active nodes' back pointers kept for
// the trace back.
#include "align/viterbi.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace swh::align {
namespace {

constexpr float kImpossible = -std::numeric_limits<float>::infinity();
constexpr std::uint8_t kEntered = 3;  // a first state reached from another node

// What one active node was in one frame: where each state came from, and its exit.
struct Back {
  int node = 0;
  int predecessor = -1;  // the node its first state was entered from, this frame
  float exit = kImpossible;
  std::array<std::uint8_t, 3> from{};  // the state each came from, or kEntered
  std::uint8_t exit_from = 2;
};

struct NodeModel {
  std::array<int, 3> columns{};
  float frame_log = 0;
  std::array<std::array<float, 4>, 3> log_transition{};
};

}  // namespace

std::vector<int> network_senones(const AcousticModel& model, const HmmNetwork& network) {
  std::vector<int> out;
  for (const HmmNode& n : network.nodes)
    for (const int s : model.phones[static_cast<std::size_t>(n.phone)].senones) out.push_back(s);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::optional<ViterbiPath> viterbi(const AcousticModel& model, const HmmNetwork& network,
                                   const SenoneScores& scores, const ViterbiOptions& options) {
  const std::size_t nodes = network.nodes.size(), frames = scores.frames;
  if (frames == 0 || nodes == 0) return std::nullopt;
  std::vector<NodeModel> node_models(nodes);
  for (std::size_t n = 0; n < nodes; ++n) {
    const PhoneHmm& phone = model.phones[static_cast<std::size_t>(network.nodes[n].phone)];
    node_models[n].frame_log = network.nodes[n].frame_log;
    for (int s = 0; s < 3; ++s) {
      node_models[n].columns[static_cast<std::size_t>(s)] =
          scores.column[static_cast<std::size_t>(phone.senones[static_cast<std::size_t>(s)])];
      for (int to = 0; to < 4; ++to) {
        const float p = model.transition(phone.tmat, s, to);
        node_models[n].log_transition[static_cast<std::size_t>(s)][static_cast<std::size_t>(to)] =
            p > 0 ? std::log(p) : kImpossible;
      }
    }
  }
  std::vector<float> state(nodes * 3, kImpossible), entry(nodes, kImpossible);
  std::vector<int> entry_from(nodes, -1);
  std::vector<std::uint8_t> listed(nodes, 0);
  std::vector<int> active, next;
  std::vector<Back> backs;
  std::vector<std::size_t> frame_first(frames + 1, 0);
  std::vector<float> exits(nodes, kImpossible);

  for (const HmmArc& a : network.starts) {
    const auto to = static_cast<std::size_t>(a.to);
    if (a.log_weight > entry[to]) {
      entry[to] = a.log_weight;
      entry_from[to] = -1;
    }
    if (!listed[to]) {
      listed[to] = 1;
      next.push_back(a.to);
    }
  }
  for (std::size_t t = 0; t < frames; ++t) {
    // Nodes entered this frame join the active ones.
    std::sort(next.begin(), next.end());
    active.swap(next);
    next.clear();
    for (const int n : active) listed[static_cast<std::size_t>(n)] = 0;
    const float* emission = scores.row(t);
    float best = kImpossible;
    for (const int n : active) {
      const auto k = static_cast<std::size_t>(n);
      const NodeModel& m = node_models[k];
      float* s = &state[k * 3];
      const auto& lt = m.log_transition;
      Back b;
      b.node = n;
      // The states in reverse order, each from the previous frame's values.
      float s2 = s[2] + lt[2][2];
      b.from[2] = 2;
      if (const float c = s[1] + lt[1][2]; c > s2) {
        s2 = c;
        b.from[2] = 1;
      }
      if (const float c = s[0] + lt[0][2]; c > s2) {
        s2 = c;
        b.from[2] = 0;
      }
      float s1 = s[1] + lt[1][1];
      b.from[1] = 1;
      if (const float c = s[0] + lt[0][1]; c > s1) {
        s1 = c;
        b.from[1] = 0;
      }
      float s0 = s[0] + lt[0][0];
      b.from[0] = 0;
      if (entry[k] > s0) {
        s0 = entry[k];
        b.from[0] = kEntered;
        b.predecessor = entry_from[k];
      }
      entry[k] = kImpossible;
      s[0] = s0 + emission[m.columns[0]] + m.frame_log;
      s[1] = s1 + emission[m.columns[1]] + m.frame_log;
      s[2] = s2 + emission[m.columns[2]] + m.frame_log;
      best = std::max({best, s[0], s[1], s[2]});
      backs.push_back(b);
    }
    // The beam, the exits, and the nodes they enter next frame.
    const float floor = best - static_cast<float>(options.beam);
    std::size_t kept = frame_first[t];
    for (std::size_t i = frame_first[t]; i < backs.size(); ++i) {
      Back b = backs[i];
      const auto k = static_cast<std::size_t>(b.node);
      float* s = &state[k * 3];
      if (std::max({s[0], s[1], s[2]}) < floor) {
        s[0] = s[1] = s[2] = kImpossible;
        continue;
      }
      const auto& lt = node_models[k].log_transition;
      for (std::uint8_t from = 0; from < 3; ++from) {
        const float c = s[from] + lt[from][3];
        if (c > b.exit) {
          b.exit = c;
          b.exit_from = from;
        }
      }
      backs[kept++] = b;
      if (!listed[k]) {
        listed[k] = 1;
        next.push_back(b.node);
      }
      if (b.exit < floor) continue;
      for (const HmmArc& a : network.nodes[k].next) {
        const auto to = static_cast<std::size_t>(a.to);
        if (b.exit + a.log_weight > entry[to]) {
          entry[to] = b.exit + a.log_weight;
          entry_from[to] = b.node;
        }
        if (!listed[to]) {
          listed[to] = 1;
          next.push_back(a.to);
        }
      }
    }
    backs.resize(kept);
    frame_first[t + 1] = backs.size();
  }

  // The best end, then back frame by frame.
  const auto find = [&](std::size_t t, int node) -> const Back* {
    const auto first = backs.begin() + static_cast<std::ptrdiff_t>(frame_first[t]),
               last = backs.begin() + static_cast<std::ptrdiff_t>(frame_first[t + 1]);
    const auto it =
        std::lower_bound(first, last, node, [](const Back& b, int n) { return b.node < n; });
    return it != last && it->node == node ? &*it : nullptr;
  };
  // A frame's records are in node order: appended in the active list's order.
  const Back* end = nullptr;
  float end_score = kImpossible;
  for (const HmmArc& a : network.ends)
    if (const Back* b = find(frames - 1, a.to); b && b->exit + a.log_weight > end_score) {
      end = b;
      end_score = b->exit + a.log_weight;
    }
  if (!end || end_score == kImpossible) return std::nullopt;

  ViterbiPath path;
  path.score = end_score;
  int node = end->node, s = end->exit_from;
  PathNode current;
  current.node = node;
  current.end = static_cast<int>(frames);
  current.score = end->exit;
  for (std::size_t t = frames; t-- > 0;) {
    const Back* b = find(t, node);
    const std::uint8_t from = b->from[static_cast<std::size_t>(s)];
    if (from == s) continue;
    current.states[static_cast<std::size_t>(s)] = static_cast<int>(t);
    if (from != kEntered) {
      s = from;
      continue;
    }
    // Entered at t from the predecessor's exit at t − 1 (or the start).
    path.nodes.push_back(current);
    if (b->predecessor < 0) break;
    const Back* before = find(t - 1, b->predecessor);
    path.nodes.back().score -= before->exit;
    node = b->predecessor;
    s = before->exit_from;
    current = PathNode{};
    current.node = node;
    current.end = static_cast<int>(t);
    current.score = before->exit;
  }
  std::reverse(path.nodes.begin(), path.nodes.end());
  return path;
}

std::vector<int> frame_senones(const AcousticModel& model, const HmmNetwork& network,
                               const ViterbiPath& path, std::size_t frames) {
  std::vector<int> out(frames, -1);
  for (const PathNode& n : path.nodes) {
    const PhoneHmm& phone = model.phones[static_cast<std::size_t>(
        network.nodes[static_cast<std::size_t>(n.node)].phone)];
    for (std::size_t s = 0; s < 3; ++s) {
      const int begin = n.states[s], end = s < 2 ? n.states[s + 1] : n.end;
      for (int t = std::max(begin, 0); t < end && static_cast<std::size_t>(t) < frames; ++t)
        out[static_cast<std::size_t>(t)] = phone.senones[s];
    }
  }
  return out;
}

}  // namespace swh::align
