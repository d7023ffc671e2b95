// The performer's script: the true minimum (against brute force), coverage, even spread,
// determinism for a seed, and the unit-spec outputs.
#include "author/script.hpp"

#include <gtest/gtest.h>

#include <random>

#include "random_grammar.hpp"

namespace swh::author {
namespace {

const std::string kTutor = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
const std::string kKitchen = SWH_PROJECT_FIXTURES "/grammars/kitchen.grammar";

std::vector<int> coverage(const Network& n, const Script& s) {
  std::vector<int> times(n.edges.size(), 0);
  for (const ScriptLine& line : s.lines) {
    // Each line is a complete path.
    int state = n.start;
    for (int e : line.edges) {
      EXPECT_EQ(n.edges[static_cast<std::size_t>(e)].from, state);
      state = n.edges[static_cast<std::size_t>(e)].to;
      ++times[static_cast<std::size_t>(e)];
    }
    EXPECT_EQ(state, n.final);
  }
  return times;
}

void expect_covers(const Network& n, const Script& s, int k) {
  std::vector<int> times = coverage(n, s);
  for (std::size_t e = 0; e < n.edges.size(); ++e) {
    if (!n.edges[e].empty()) {
      EXPECT_GE(times[e], k) << n.edges[e].text();
    }
    EXPECT_EQ(times[e], s.recordings[e]);
  }
}

// The fewest paths (with repetition) covering every phrase k times, by trying every multiset
// of paths of growing size.
std::size_t brute_force_minimum(const Network& n, int k) {
  std::vector<Path> paths;
  Generator generator(n);
  generator.unconstrained().for_each(100, [&](const Path& p) {
    paths.push_back(p);
    return true;
  });
  std::vector<int> phrases;
  for (std::size_t e = 0; e < n.edges.size(); ++e) {
    if (!n.edges[e].empty()) phrases.push_back(static_cast<int>(e));
  }
  if (phrases.empty()) return 0;
  for (std::size_t size = 1;; ++size) {
    std::vector<std::size_t> pick(size, 0);  // non-decreasing indices into paths
    while (true) {
      std::vector<int> times(n.edges.size(), 0);
      for (std::size_t i : pick) {
        for (int e : paths[i]) ++times[static_cast<std::size_t>(e)];
      }
      bool covered = std::all_of(phrases.begin(), phrases.end(),
                                 [&](int e) { return times[static_cast<std::size_t>(e)] >= k; });
      if (covered) return size;
      std::size_t i = size;
      while (i > 0 && pick[i - 1] == paths.size() - 1) --i;
      if (i == 0) break;
      ++pick[i - 1];
      for (std::size_t j = i; j < size; ++j) pick[j] = pick[i - 1];
    }
  }
}

TEST(Script, TutorNeedsFourLines) {
  Network n = compile_network(load_grammar(kTutor));
  Script s = write_script(n);
  ASSERT_EQ(s.lines.size(), 4u);
  expect_covers(n, s, 1);
  EXPECT_EQ(s.bottleneck.size(), 4u) << "the four predicates, no two of which share a line";
  for (const ScriptLine& line : s.lines) {
    EXPECT_EQ(n.edges[static_cast<std::size_t>(line.edges.front())].text(), "on that run")
        << "optional phrases are recorded rather than skipped";
  }
  // Each action is recorded twice: the spread is even.
  for (std::size_t e = 0; e < n.edges.size(); ++e) {
    if (n.edges[e].text().starts_with("to ")) {
      EXPECT_EQ(s.recordings[e], 2) << n.edges[e].text();
    }
  }
}

TEST(Script, RenditionsMultiplyAndCombineDifferently) {
  Network n = compile_network(load_grammar(kTutor));
  Script s = write_script(n, {2, 1});
  ASSERT_EQ(s.lines.size(), 8u);
  expect_covers(n, s, 2);
  std::set<std::string> distinct;
  for (const ScriptLine& line : s.lines) distinct.insert(path_text(n, line.edges));
  EXPECT_EQ(distinct.size(), 8u) << "two renditions of a phrase meet different neighbours";
}

TEST(Script, SeedsGiveAlternativesOfTheSameSize) {
  Network n = compile_network(load_grammar(kKitchen));
  Script a = write_script(n, {1, 1});
  Script again = write_script(n, {1, 1});
  Script b = write_script(n, {1, 2});
  ASSERT_EQ(a.lines.size(), again.lines.size());
  for (std::size_t i = 0; i < a.lines.size(); ++i)
    EXPECT_EQ(a.lines[i].edges, again.lines[i].edges);
  EXPECT_EQ(a.lines.size(), b.lines.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.lines.size(); ++i) differs |= a.lines[i].edges != b.lines[i].edges;
  EXPECT_TRUE(differs);
  expect_covers(n, a, 1);
  expect_covers(n, b, 1);
  EXPECT_EQ(a.lines.size(), a.bottleneck.size());
}

TEST(Script, MinimumMatchesBruteForceOnRandomGrammars) {
  std::mt19937_64 rng(7);
  int checked = 0;
  for (int trial = 0; trial < 400 && checked < 120; ++trial) {
    Grammar g =
        parse_grammar(testing::random_grammar_text(rng, 2 + static_cast<int>(rng() % 4)), "r");
    Network n = compile_network(g);
    BigCount paths = count_network(n).utterances;
    if (!(paths <= BigCount(10))) continue;  // keep brute force quick
    for (int k : {1, 2}) {
      if (k == 2 && !(paths <= BigCount(6))) continue;
      Script s = write_script(n, {k, static_cast<std::uint64_t>(trial)});
      ASSERT_EQ(s.lines.size(), brute_force_minimum(n, k)) << script_text(n, s);
      expect_covers(n, s, k);
      EXPECT_EQ(s.lines.size(), s.bottleneck.size() * static_cast<std::size_t>(k))
          << "the cut certifies the minimum";
    }
    ++checked;
  }
  EXPECT_GE(checked, 100);
}

TEST(Script, OutputsForThePerformerAndTheUnitSpec) {
  Network n = compile_network(load_grammar(kTutor));
  Script s = write_script(n, {1, 3});
  std::string text = script_text(n, s);
  EXPECT_NE(text.find("  1  on that run | you "), std::string::npos) << text;
  EXPECT_NE(text.find("4 lines"), std::string::npos);
  nlohmann::json spec = nlohmann::json::parse(script_json(n, s));
  EXPECT_EQ(spec["line_count"], 4);
  EXPECT_EQ(spec["lines"][0]["phrases"].size(), 3u);
  EXPECT_EQ(spec["edges"].size(), 7u);
  for (const auto& line : spec["lines"]) {
    for (const auto& phrase : line["phrases"]) EXPECT_GE(n.find_edge(phrase["edge"]), 0);
  }
  std::string csv = script_csv(n, s);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 12) << csv;
  EXPECT_EQ(csv.rfind("line,line_id,phrase,edge_id,content_key,words\n1,s", 0), 0u) << csv;
  // Line ids depend on the line's edges only.
  std::set<std::string> ids;
  for (const ScriptLine& line : s.lines) ids.insert(line.id);
  EXPECT_EQ(ids.size(), 4u);
}

TEST(Script, LinesAreUtterancesSomeContextAllows) {
  // Each greeting goes with one offer only: a careless pairing would ask the performer for
  // "welcome back | shall we start a new run?", which no context allows.
  Network n = compile_network(
      parse_grammar("Start -> Greeting Offer Sign\n"
                    "Greeting -> hello there %  IF: not returning(cxt)\n"
                    "Greeting -> welcome back %  IF: returning(cxt)\n"
                    "Greeting -> hi again %  IF: returning(cxt) and mode(cxt) = fast\n"
                    "Offer -> shall we start a new run? %  IF: not returning(cxt)\n"
                    "Offer -> ready to pick up where you left off? %  IF: returning(cxt)\n"
                    "Offer -> jump right in %  IF: mode(cxt) = fast\n"
                    "Sign -> see you  IF: mode(cxt) != fast\nSign -> bye  IF: mode(cxt) = fast\n",
                    "g"));
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Script s = write_script(n, {1, seed});
    EXPECT_EQ(s.lines.size(), 3u);
    expect_covers(n, s, 1);
    for (const ScriptLine& line : s.lines) {
      EXPECT_TRUE(line.possible) << "seed " << seed << ": " << path_text(n, line.edges);
    }
  }
  // When the flow forces a contradiction, the line is kept and marked.
  Network forced = compile_network(
      parse_grammar("Start -> A B\nA -> x %  IF: f(cxt)\nB -> y  IF: not f(cxt)\n", "g"));
  Script s = write_script(forced);
  ASSERT_EQ(s.lines.size(), 1u);
  EXPECT_FALSE(s.lines[0].possible);
  EXPECT_NE(script_text(forced, s).find("(*) no single context allows this line"),
            std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(script_json(forced, s))["lines"][0]["possible"], false);
}

TEST(Script, RefusesSillyRenditions) {
  Network n = compile_network(load_grammar(kTutor));
  EXPECT_THROW(write_script(n, {0, 1}), Error);
  EXPECT_THROW(write_script(n, {1001, 1}), Error);
}

}  // namespace
}  // namespace swh::author
