// The phrasal network: the paper's Figure 4 for the tutor grammar, stable edge ids, content
// keys, and agreement with direct derivation on random grammars.
#include "author/network.hpp"

#include <gtest/gtest.h>

#include <random>

#include "author/generator.hpp"
#include "author/path_count.hpp"
#include "core/file.hpp"
#include "random_grammar.hpp"

namespace swh::author {
namespace {

const std::string kTutor = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
const std::string kKitchen = SWH_PROJECT_FIXTURES "/grammars/kitchen.grammar";

const Edge* edge_saying(const Network& n, const std::string& text) {
  for (const Edge& e : n.edges) {
    if (e.text() == text) return &e;
  }
  return nullptr;
}

// The phrase texts of every path valid in the context.
std::set<std::string> network_utterances(const Network& n, const Context& cxt) {
  Generator generator(n);
  std::set<std::string> texts;
  generator.lattice(cxt).for_each(1000000, [&](const Path& p) {
    texts.insert(path_text(n, p));
    return true;
  });
  return texts;
}

const Context kNoFeatures = Context::from_json(nlohmann::json::object());

TEST(Network, TutorIsFigureFour) {
  Network n = compile_network(load_grammar(kTutor));
  NetworkCounts counts = count_network(n);
  EXPECT_EQ(counts.utterances, BigCount(16));
  EXPECT_EQ(counts.phrases, 7u);
  EXPECT_EQ(counts.empty_edges, 1u) << "the empty edge that skips the frame";
  EXPECT_EQ(counts.states, 4u);

  const Edge* still_quick = edge_saying(n, "you still were too quick");
  ASSERT_NE(still_quick, nullptr);
  EXPECT_EQ(still_quick->functions, (std::vector<std::string>{"correct-error", "reminder"}));
  EXPECT_EQ(n.condition_text(*still_quick),
            "error-type(cxt) = early and info(cxt) = prev-info(cxt) and type(cxt) = action-error");
  const Edge* frame = edge_saying(n, "on that run");
  ASSERT_NE(frame, nullptr);
  EXPECT_EQ(frame->functions, std::vector<std::string>{"contrast"});
  EXPECT_EQ(frame->from, n.start);
  // The empty edge runs parallel to the frame, and the four middle phrases share their ends.
  int empty_edges_from_start = 0;
  for (int e : n.out_edges[static_cast<std::size_t>(n.start)]) {
    const Edge& edge = n.edges[static_cast<std::size_t>(e)];
    if (edge.empty()) {
      ++empty_edges_from_start;
      EXPECT_EQ(edge.to, frame->to);
      EXPECT_TRUE(edge.conditions.empty());
    }
  }
  EXPECT_EQ(empty_edges_from_start, 1);
  for (const char* middle :
       {"you waited too long", "you still waited too long", "you were too quick"}) {
    const Edge* e = edge_saying(n, middle);
    ASSERT_NE(e, nullptr) << middle;
    EXPECT_EQ(e->from, still_quick->from);
    EXPECT_EQ(e->to, still_quick->to);
  }
  std::set<std::string> ids;
  for (const Edge& e : n.edges) {
    EXPECT_EQ(e.id.size(), 13u);
    EXPECT_EQ(e.id[0], 'e');
    ids.insert(e.id);
  }
  EXPECT_EQ(ids.size(), n.edges.size());
}

TEST(Network, EdgeIdsSurviveUnrelatedEdits) {
  std::string tutor = read_file(kTutor);
  Network before = compile_network(parse_grammar(tutor, "tutor"));
  // Add a third action, and reword one predicate.
  std::string edited = tutor + "Action    -> to spin around %\n    IF: error-action(cxt) = spin\n";
  std::string reworded = edited;
  reworded.replace(reworded.find("waited too long"), 15, "waited far too long");
  Network after = compile_network(parse_grammar(reworded, "tutor-edited"));
  std::set<std::string> after_ids;
  for (const Edge& e : after.edges) after_ids.insert(e.id);
  for (const Edge& e : before.edges) {
    bool reworded_edge = e.text().find("waited too long") != std::string::npos;
    EXPECT_EQ(after_ids.contains(e.id), !reworded_edge) << e.text();
  }
  const Edge* spin = edge_saying(after, "to spin around");
  ASSERT_NE(spin, nullptr);
  EXPECT_EQ(spin->functions, std::vector<std::string>{"correct-action"}) << "inherited";
}

TEST(Network, ContentKeysIgnoreFunctionCaseAndPunctuation) {
  Network n = compile_network(
      parse_grammar("Start -> Opening Rest\nOpening -> Ow, dude! %  IF: hurt(cxt)  AS: sympathy\n"
                    "Opening -> ow dude %  AS: surprise\nRest -> look out\n",
                    "g"));
  const Edge* a = edge_saying(n, "Ow, dude!");
  const Edge* b = edge_saying(n, "ow dude");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->content_key, b->content_key);
  EXPECT_NE(a->id, b->id);
  EXPECT_NE(a->content_key, edge_saying(n, "look out")->content_key);
}

TEST(Network, PhrasesCombinePartsOfDifferentProductions) {
  // "B -> y %" ends a phrase begun by "Start -> x B": one edge "x y", and the break inside an
  // alternative that others lack makes its own boundary.
  Network n = compile_network(parse_grammar("Start -> x B z\nB -> y %\nB -> w\n", "g"));
  std::set<std::string> texts;
  for (const Edge& e : n.edges) texts.insert(e.text());
  EXPECT_EQ(texts, (std::set<std::string>{"x y", "z", "x w z"}));
  EXPECT_EQ(count_network(n).utterances, BigCount(2));
}

TEST(Network, ConditionOnAnEmptyProductionStaysOnItsEmptyEdge) {
  Network n = compile_network(parse_grammar(
      "Start -> Lead Body\nLead -> well %\nLead -> ε\n  IF: terse(cxt)\nBody -> go\n", "g"));
  Generator g(n);
  EXPECT_EQ(g.lattice(Context::parse(R"({"terse": true})")).count(), BigCount(2));
  EXPECT_EQ(g.lattice(Context::parse(R"({"terse": false})")).count(), BigCount(1));
}

TEST(Network, KitchenGrammar) {
  Network n = compile_network(load_grammar(kKitchen));
  NetworkCounts counts = count_network(n);
  // Every wording multiplies out: 7 openings × (3 + 3·16) verdicts × 4·12 advice × 4 closings.
  EXPECT_EQ(counts.utterances, BigCount(7 * 51 * 48 * 4));
  EXPECT_EQ(counts.phrases, 3u + 3 + 3 + 3 + 16 + 4 + 12 + 3);
}

TEST(Network, AgreesWithDirectDerivationOnRandomGrammars) {
  std::mt19937_64 rng(20261214);
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string text = testing::random_grammar_text(rng, 2 + static_cast<int>(rng() % 5));
    GrammarCheck check = check_grammar(text, "random");
    ASSERT_TRUE(check.ok()) << text;
    const Grammar& g = *check.grammar;
    Network n = compile_network(g);
    for (int c = 0; c < 4; ++c) {
      Context cxt = testing::random_context(rng);
      ASSERT_EQ(network_utterances(n, cxt), testing::derived_utterances(g, &cxt))
          << text << "\ncontext " << cxt.features().dump();
    }
    // With no feature set, conditions like f0(cxt) = v0 fail: compare the unconditional set
    // through a grammar stripped of its conditions.
    std::string plain;
    for (std::size_t pos = 0; pos < text.size();) {
      std::size_t end = text.find('\n', pos);
      std::string line = text.substr(pos, end - pos);
      if (line.find("IF:") == std::string::npos) plain += line + "\n";
      pos = end + 1;
    }
    Grammar unconditioned = parse_grammar(plain, "plain");
    Network all = compile_network(unconditioned);
    std::set<std::string> derived = testing::derived_utterances(unconditioned, nullptr);
    EXPECT_EQ(network_utterances(all, kNoFeatures), derived) << plain;
    if (testing::derive(unconditioned, unconditioned.start).size() == derived.size()) {
      EXPECT_EQ(count_network(all).utterances, BigCount(derived.size())) << plain;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100) << "too few random grammars had distinct utterances";
}

}  // namespace
}  // namespace swh::author
