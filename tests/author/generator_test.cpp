// The run-time generator: lattices for contexts, counts, ranking, uniform sampling and the
// explanation of contexts that admit nothing.
#include "author/generator.hpp"

#include <gtest/gtest.h>

#include <map>

#include "random_grammar.hpp"

namespace swh::author {
namespace {

const std::string kTutor = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
const std::string kKitchen = SWH_PROJECT_FIXTURES "/grammars/kitchen.grammar";
const std::string kKitchenContexts = SWH_PROJECT_FIXTURES "/grammars/kitchen-contexts.jsonl";

const char* kEarlyGrab = R"({"contrastive": true, "type": "action-error", "error-type": "early",
  "error-action": "grab", "info": "early-grab", "prev-info": "early-grab"})";

std::set<std::string> texts(const Lattice& lattice) {
  std::set<std::string> out;
  lattice.for_each(1000000, [&](const Path& p) {
    out.insert(path_text(lattice.network(), p));
    return true;
  });
  return out;
}

TEST(Generator, TutorContext) {
  Generator g(compile_network(load_grammar(kTutor)));
  Lattice lattice = g.lattice(Context::parse(kEarlyGrab));
  EXPECT_EQ(lattice.count(), BigCount(4));
  EXPECT_EQ(texts(lattice),
            (std::set<std::string>{"on that run | you still were too quick | to grab the board",
                                   "on that run | you were too quick | to grab the board",
                                   "you still were too quick | to grab the board",
                                   "you were too quick | to grab the board"}));
  Lattice plain = g.lattice(
      Context::parse(R"({"type": "action-error", "error-type": "late", "error-action": "jump"})"));
  EXPECT_EQ(texts(plain), std::set<std::string>{"you waited too long | to jump off"});
  EXPECT_EQ(g.unconstrained().count(), BigCount(16));
}

TEST(Generator, PathsByIndexAreEveryPathOnce) {
  Generator g(compile_network(load_grammar(kTutor)));
  Lattice all = g.unconstrained();
  std::set<Path> seen;
  std::vector<Path> listed;
  all.for_each(100, [&](const Path& p) {
    listed.push_back(p);
    return true;
  });
  ASSERT_EQ(listed.size(), 16u);
  for (std::uint64_t i = 0; i < 16; ++i) {
    Path p = all.path_at(BigCount(i));
    EXPECT_EQ(p, listed[i]) << "path_at follows the enumeration order";
    seen.insert(p);
  }
  EXPECT_EQ(seen.size(), 16u);
  EXPECT_TRUE(all.path_at(BigCount(16)).empty()) << "out of range";
  std::size_t stopped = 0;
  all.for_each(100, [&](const Path&) { return ++stopped < 5; });
  EXPECT_EQ(stopped, 5u);
}

TEST(Generator, SamplesUniformly) {
  Generator g(compile_network(load_grammar(kKitchen)));
  Lattice lattice = g.lattice(Context::parse(
      R"({"first-turn": false, "result": "good", "next-step": "taste", "mood": "ok"})"));
  // Attention or nothing × praise × connectors (the step is fixed, no urgency, no cheer).
  ASSERT_EQ(lattice.count(), BigCount(4 * 3 * 4));
  std::mt19937_64 rng(42);
  std::map<Path, int> hits;
  const int draws = 48 * 400;
  for (int i = 0; i < draws; ++i) ++hits[lattice.sample(rng)];
  ASSERT_EQ(hits.size(), 48u);
  // Chi-square with 47 degrees of freedom: 99.9th percentile is about 82.7.
  double chi2 = 0;
  for (const auto& [path, n] : hits) chi2 += (n - 400.0) * (n - 400.0) / 400.0;
  EXPECT_LT(chi2, 82.7);
  std::mt19937_64 same(42);
  EXPECT_EQ(lattice.sample(same), [&] {
    std::mt19937_64 again(42);
    return lattice.sample(again);
  }()) << "seeded";
}

TEST(Generator, ExplainsAnEmptyLattice) {
  Generator g(compile_network(load_grammar(kTutor)));
  Context sideways = Context::parse(
      R"({"type": "action-error", "error-type": "sideways", "error-action": "grab"})");
  Lattice lattice = g.lattice(sideways);
  ASSERT_TRUE(lattice.empty());
  EXPECT_TRUE(texts(lattice).empty());
  std::mt19937_64 rng(1);
  EXPECT_TRUE(lattice.sample(rng).empty());
  std::vector<ClosePath> closest = lattice.explain(3);
  ASSERT_EQ(closest.size(), 3u);
  const Network& n = g.network();
  for (const ClosePath& c : closest) ASSERT_FALSE(c.failed_conditions.empty());
  EXPECT_EQ(closest[0].failed_conditions.size(), 1u) << "one condition short";
  std::string failed = n.conditions[static_cast<std::size_t>(closest[0].failed_conditions[0])].text;
  EXPECT_TRUE(failed == "error-type(cxt) = late" || failed == "error-type(cxt) = early") << failed;
  EXPECT_GE(closest[2].failed_conditions.size(), closest[0].failed_conditions.size());
}

TEST(Generator, KitchenContextsAgreeWithDerivation) {
  Grammar grammar = load_grammar(kKitchen);
  Generator g(compile_network(grammar));
  std::vector<Context> contexts = load_contexts(kKitchenContexts);
  ASSERT_GE(contexts.size(), 50u);
  std::vector<testing::Derivation> derivations = testing::derive(grammar, grammar.start);
  ASSERT_EQ(derivations.size(), 68544u);
  std::set<std::string> distinct_lattices;
  int empty = 0;
  for (const Context& cxt : contexts) {
    Lattice lattice = g.lattice(cxt);
    std::set<std::string> derived = testing::valid_utterances(grammar, derivations, &cxt);
    ASSERT_EQ(texts(lattice), derived) << cxt.features().dump();
    EXPECT_EQ(lattice.count(), BigCount(derived.size()));
    std::string signature;
    for (std::size_t e = 0; e < g.network().edges.size(); ++e)
      signature += lattice.contains(static_cast<int>(e)) ? '1' : '0';
    distinct_lattices.insert(signature);
    if (lattice.empty()) {
      ++empty;
      EXPECT_FALSE(lattice.explain().empty());
    }
  }
  EXPECT_EQ(empty, 3);
  EXPECT_GE(distinct_lattices.size(), 40u);
}

TEST(Generator, LoadsContextsInEveryShape) {
  EXPECT_EQ(parse_contexts(R"({"a": 1})", "one").size(), 1u);
  EXPECT_EQ(parse_contexts(R"([{"a": 1}, {"a": 2}])", "array").size(), 2u);
  EXPECT_EQ(parse_contexts("{\"a\": 1}\n\n{\"a\": 2}\n{\"a\": 3}\n", "lines").size(), 3u);
  try {
    parse_contexts("{\"a\": 1}\n{\"a\" 2}\n", "bad.jsonl");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().source, "bad.jsonl");
    EXPECT_EQ(e.where().line, 2) << e.what();
  }
  try {
    parse_contexts("{\"a\": 1,\n \"b\" 2}", "bad.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 2) << e.what();
  }
  EXPECT_THROW(parse_contexts("[1, 2]", "numbers.json"), Error);
}

}  // namespace
}  // namespace swh::author
