// Proposals for a simulated session, ingested and aligned as a capture day's are: pitch
// accents and gesture strokes against the simulator's truth, phases within 100 ms, runs kept
// as history, and nothing an analyst decided touched when the session is proposed again.
#include "review/session_proposals.hpp"
#include "review/truth_score.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "align/aligner.hpp"
#include "align/session_alignment.hpp"
#include "core/error.hpp"
#include "core/file.hpp"
#include "ingest/session.hpp"
#include "ingest/take_ingest.hpp"
#include "support/simulated_session.hpp"
#include "support/temp_folder.hpp"

namespace swh::review {
namespace {

namespace fs = std::filesystem;

class SessionProposals : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    swh::testing::TempFolderTest::SetUp();
    if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
    store_.emplace(ingest::Store::open(path("store"), ingest::Store::Mode::create));
    ingest::SessionSpec spec;
    spec.name = "day1";
    spec.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
    spec.mocap_origin = "00:00:00:00";
    spec.renditions = 2;
    ingest::create_session(*store_, spec);
    session_ = swh::testing::simulated_session("25", 2);
    for (const auto& entry : fs::directory_iterator(session_)) {
      if (!entry.is_directory()) continue;
      ingest::IngestRequest r;
      r.session = "day1";
      r.paths = {entry.path().string()};
      ingest::ingest_take(*store_, r);
    }
    align::Aligner aligner;
    align::align_session(*store_, aligner, "day1", {});
  }
  std::vector<db::ProposalRecord> current(const std::string& take) {
    db::Catalog& catalog = store_->catalog();
    const db::TakeRecord record =
        ingest::require_take(catalog, ingest::require_session(*store_, "day1"), take);
    return catalog.proposals(catalog.latest_proposal_run(record.id)->id);
  }
  std::optional<ingest::Store> store_;
  std::string session_;
};

TEST_F(SessionProposals, AccentsStrokesAndPhasesMeetTheTruth) {
  const std::vector<TakeProposals> done = propose_session(*store_, "day1", {});
  ASSERT_EQ(done.size(), 8u);
  ProposalScore score;
  for (const TakeProposals& t : done) {
    ASSERT_TRUE(t.proposed) << t.take;
    EXPECT_GE(t.accents, 2u) << t.take;
    const std::vector<db::ProposalRecord> proposals = current(t.take);
    score += score_against_truth(proposals, session_ + "/S01_" + t.take + "/truth.json", t.take);
    // Every phrase's candidates are proposed, the first and the last marked as landmarks.
    std::map<int, std::pair<bool, bool>> landmarks;
    for (const db::ProposalRecord& r : proposals) {
      EXPECT_EQ(r.state, "proposed");
      if (r.kind != "pitch_accent") continue;
      const nlohmann::json details = nlohmann::json::parse(r.details);
      landmarks[r.phrase].first |= details["first"].get<bool>();
      landmarks[r.phrase].second |= details["last"].get<bool>();
    }
    EXPECT_EQ(landmarks.size(), t.phrases) << t.take;
    for (const auto& [phrase, ends] : landmarks) {
      EXPECT_TRUE(ends.first && ends.second) << t.take << " phrase " << phrase;
    }
  }
  for (const std::string& miss : score.misses) std::printf("%s\n", miss.c_str());
  std::printf(
      "accents within 50 ms: %zu of %zu phrases; strokes within 50 ms: %zu of %zu; phase "
      "boundaries within 100 ms: %zu of %zu\n",
      score.accents_met, score.phrases, score.strokes_met, score.gestures,
      score.phase_boundaries_met, score.phase_boundaries);
  EXPECT_EQ(score.phrases, 24u);
  EXPECT_GE(static_cast<double>(score.accents_met), 0.9 * static_cast<double>(score.phrases));
  EXPECT_GE(static_cast<double>(score.strokes_met), 0.9 * static_cast<double>(score.gestures));
  EXPECT_EQ(score.phase_boundaries_met, score.phase_boundaries);
}

TEST_F(SessionProposals, RunsAreHistoryAndAnalystsDecisionsStay) {
  propose_session(*store_, "day1", {});
  // The same version over the same alignment and media: nothing to do.
  for (const TakeProposals& t : propose_session(*store_, "day1", {}))
    EXPECT_TRUE(t.skipped) << t.take;

  db::Catalog& catalog = store_->catalog();
  const std::vector<db::ProposalRecord> before = current("L001_T01");
  ASSERT_FALSE(before.empty());
  catalog.add_decision({before.front().id, "ana", "moved", before.front().time_s + 0.02,
                        before.front().end_s + 0.02, "", ""});
  SessionProposeOptions force;
  force.force = true;
  const std::vector<TakeProposals> again = propose_session(*store_, "day1", force);
  for (const TakeProposals& t : again) {
    EXPECT_EQ(t.decided, t.take == "L001_T01") << t.take;
    EXPECT_EQ(t.proposed, t.take != "L001_T01") << t.take;
  }
  // The decided take's run and its decision are as they were.
  const std::vector<db::ProposalRecord> after = current("L001_T01");
  ASSERT_EQ(after.size(), before.size());
  EXPECT_EQ(after.front().id, before.front().id);
  EXPECT_EQ(after.front().state, "moved");
  EXPECT_EQ(after.front().time_s, before.front().time_s) << "the proposal itself is not rewritten";
}

TEST_F(SessionProposals, UnknownTakeIsNamed) {
  SessionProposeOptions one;
  one.take = "L009_T01";
  try {
    propose_session(*store_, "day1", one);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::not_found);
    EXPECT_NE(std::string(e.what()).find("L009_T01"), std::string::npos);
  }
}

}  // namespace
}  // namespace swh::review
