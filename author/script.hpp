// The performer's script (paper, section 3.1): the fewest complete utterances that together
// contain every phrase of the network at least `renditions` times, with the recordings spread
// evenly, plus the unit spec saying which edge each phrase of each line records.
//
// Stages: (1) a minimum flow with lower bounds on the network DAG (a feasible flow, reduced by
// a maximum flow from final back to start); its value is the true minimum number of lines, and
// the minimum cut gives a certificate: phrases no two of which fit in one line. (2) At that
// value, a convex-cost circulation spreads the renditions evenly over alternative phrases and
// avoids skipping optional ones. (3) The flow is split into lines, seeded, and lines that no
// context could allow exchange tails with others where that helps.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "author/generator.hpp"
#include "author/network.hpp"

namespace swh::author {

struct ScriptOptions {
  int renditions = 1;      // recordings wanted of every phrase
  std::uint64_t seed = 1;  // another seed gives another script of the same size
};

struct ScriptLine {
  int number = 0;  // 1-based, as the performer reads it
  std::string id;  // "s" + 12 hex digits of the line's edge ids: stable for the same line
  Path edges;
  // Some context could allow the whole line (judged from the simple feature tests of its
  // conditions). The writer exchanges line tails to make as many lines possible as it can.
  bool possible = true;
};

struct Script {
  ScriptOptions options;
  std::vector<ScriptLine> lines;
  // Non-empty edges no two of which lie on one path: renditions × their number lines are needed.
  std::vector<int> bottleneck;
  std::vector<int> recordings;  // per edge: how many lines record it
};

// Throws swh::Error (invalid_argument) unless 1 <= renditions <= 1000.
Script write_script(const Network& network, const ScriptOptions& options = {});

// Numbered lines for the performer, '|' at each prosodic break.
std::string script_text(const Network& network, const Script& script);
// The unit spec: lines with their phrases and edges, and every edge with its recordings.
std::string script_json(const Network& network, const Script& script);
// One row per phrase of each line: line,line_id,phrase,edge_id,content_key,words.
std::string script_csv(const Network& network, const Script& script);

}  // namespace swh::author
