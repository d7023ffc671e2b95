// Aligning a session's takes in the store: every take cut into its phrases, each tied to its
// network edge; results kept as history with the aligner's version; a take ingested under the
// wrong line flagged; the line a recording holds found.
#include "align/session_alignment.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "author/grammar.hpp"
#include "author/network.hpp"
#include "core/file.hpp"
#include "formats/audio.hpp"
#include "ingest/take_ingest.hpp"
#include "store/session.hpp"
#include "support/simulated_session.hpp"
#include "support/temp_folder.hpp"

namespace swh::align {
namespace {

namespace fs = std::filesystem;
const std::string kGrammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";

class SessionAlignment : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    swh::testing::TempFolderTest::SetUp();
    if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
    store_.emplace(swh::testing::tutor_store(path("store")));
    session_ = swh::testing::simulated_session();
  }
  std::string take(int line) const { return session_ + "/S01_L00" + std::to_string(line) + "_T01"; }
  void ingest(const std::string& folder, std::optional<int> line = std::nullopt) {
    ingest::IngestRequest r;
    r.session = "day1";
    r.paths = {folder};
    r.line = line;
    if (line) r.take = 9;
    ingest::ingest_take(*store_, r);
  }
  static Aligner& aligner() {
    static Aligner shared;
    return shared;
  }
  std::optional<store::Store> store_;
  std::string session_;
};

TEST_F(SessionAlignment, EveryTakeIsCutIntoItsEdgesPhrases) {
  for (int line = 1; line <= 4; ++line) ingest(take(line));
  std::vector<TakeAlignment> done = align_session(*store_, aligner(), "day1", {});
  ASSERT_EQ(done.size(), 4u);
  author::Network network =
      author::compile_network(author::parse_grammar(read_file(kGrammar), kGrammar));
  std::set<std::string> edge_ids;
  for (const author::Edge& e : network.edges) edge_ids.insert(e.id);
  for (const TakeAlignment& t : done) {
    EXPECT_TRUE(t.fitted) << t.take << ": " << t.note;
    EXPECT_FALSE(t.suspect) << t.take << ": " << t.note;
    EXPECT_FALSE(t.skipped);
    ASSERT_GE(t.phrases.size(), 2u) << t.take;
    for (std::size_t p = 0; p < t.phrases.size(); ++p) {
      EXPECT_TRUE(edge_ids.count(t.phrases[p].edge_id)) << t.phrases[p].edge_id;
      EXPECT_LT(t.phrases[p].start_s, t.phrases[p].end_s);
      if (p > 0) {
        EXPECT_GE(t.phrases[p].start_s, t.phrases[p - 1].end_s - 1e-9);
      }
    }
  }
  // Against the simulator's truth: each phrase where it was spoken.
  for (const TakeAlignment& t : done) {
    nlohmann::json truth =
        nlohmann::json::parse(read_file(session_ + "/S01_" + t.take + "/truth.json"));
    ASSERT_EQ(truth["phrases"].size(), t.phrases.size());
    for (std::size_t p = 0; p < t.phrases.size(); ++p) {
      EXPECT_EQ(truth["phrases"][p]["edge"], t.phrases[p].edge_id);
      EXPECT_NEAR(truth["phrases"][p]["start_s"].get<double>(), t.phrases[p].start_s, 0.08)
          << t.take << " phrase " << p;
      // espeak-ng ends a phrase's last phone where its pause event begins, after the release.
      EXPECT_NEAR(truth["phrases"][p]["end_s"].get<double>(), t.phrases[p].end_s, 0.25)
          << t.take << " phrase " << p;
    }
  }
  // Stored with the aligner's version, and not aligned again unless asked.
  store::Catalog& catalog = store_->catalog();
  store::SessionRecord session = *catalog.sessions().find("day1");
  store::TakeRecord first = catalog.takes().all(session.id).front();
  std::optional<store::AlignmentRecord> stored = catalog.alignments().latest(first.id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->aligner, kAlignerVersion);
  EXPECT_EQ(catalog.alignments().words(stored->id).size(), done[0].words);
  EXPECT_FALSE(catalog.alignments().phones(stored->id).empty());
  EXPECT_EQ(store::session_status(*store_, "day1").lines[0].takes[0].alignment,
            "aligned: " + std::to_string(done[0].phrases.size()) + " phrases");
  std::vector<TakeAlignment> again = align_session(*store_, aligner(), "day1", {});
  EXPECT_TRUE(again[0].skipped);
  EXPECT_EQ(again[0].phrases.size(), done[0].phrases.size());
  SessionAlignOptions force;
  force.force = true;
  force.take = "L001_T01";
  std::vector<TakeAlignment> forced = align_session(*store_, aligner(), "day1", force);
  ASSERT_EQ(forced.size(), 1u);
  EXPECT_FALSE(forced[0].skipped);
  sqlite::Statement history =
      catalog.database().prepare("SELECT count(*) FROM alignments WHERE take_id = ?");
  history.bind(1, first.id);
  ASSERT_TRUE(history.step());
  EXPECT_EQ(history.column_int(0), 2) << "an alignment run is appended, never overwritten";
}

TEST_F(SessionAlignment, TakeUnderTheWrongLineIsFlagged) {
  ingest(take(1), 4);  // line 1 performed, registered as line 4
  EXPECT_EQ(store::session_status(*store_, "day1").lines[3].takes[0].alignment, "not aligned");
  std::vector<TakeAlignment> done = align_session(*store_, aligner(), "day1", {});
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].suspect) << done[0].note;
  EXPECT_FALSE(done[0].note.empty());
  // The operator sees it at a glance.
  const store::TakeStatus status = store::session_status(*store_, "day1").lines[3].takes[0];
  EXPECT_TRUE(status.alignment_suspect);
  EXPECT_EQ(status.alignment.substr(0, 8), "SUSPECT:");
}

TEST_F(SessionAlignment, TheLineARecordingHoldsIsFound) {
  for (int line = 1; line <= 4; ++line) {
    std::string wav = take(line) + "/S01_L00" + std::to_string(line) + "_T01.wav";
    formats::AudioInfo info = formats::read_audio_info(wav);
    std::vector<std::pair<int, double>> fits = identify_line(
        *store_, aligner(), "day1", formats::read_audio_channel(wav, 0), info.sample_rate);
    ASSERT_FALSE(fits.empty());
    EXPECT_EQ(fits.front().first, line);
  }
}

TEST_F(SessionAlignment, UnknownSessionOrTake) {
  EXPECT_THROW(align_session(*store_, aligner(), "day9", {}), Error);
  SessionAlignOptions one;
  one.take = "L009_T01";
  EXPECT_THROW(align_session(*store_, aligner(), "day1", one), Error);
}

}  // namespace
}  // namespace swh::align
