// The drop-folder watcher fed by the simulator in real time: every take ingested once, only
// when complete, synced to truth; takes that arrived while it was down picked up; flat
// deliveries grouped by their names.
#include "ingest/drop_folder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "align/session_alignment.hpp"
#include "core/file.hpp"
#include "store/session.hpp"
#include "support/run_program.hpp"
#include "support/simulated_session.hpp"
#include "support/small_disk.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::ingest {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class DropFolderTest : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    swh::testing::TempFolderTest::SetUp();
    if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
    store_.emplace(store::Store::open(path("store"), store::Store::Mode::create));
    store::SessionSpec spec;
    spec.name = "day1";
    spec.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
    spec.mocap_origin = "00:00:00:00";
    spec.drop_folder = path("drop");
    store::create_session(*store_, spec);
  }
  DropFolderOptions options() const {
    DropFolderOptions o;
    o.session = "day1";
    o.settle_s = 0.3;
    o.rescan_s = 1;
    return o;
  }
  LogSink log() {
    return [this](LogLevel level, const std::string& text) {
      if (level == LogLevel::error) errors.push_back(text);
    };
  }
  // Polls until `count` takes are ingested or a minute passes.
  std::vector<IngestOutcome> poll_until(DropFolderWatcher& watcher, std::size_t count,
                                        const std::function<bool()>& still_delivering = {}) {
    std::vector<IngestOutcome> all;
    auto deadline = std::chrono::steady_clock::now() + 60s;
    while (std::chrono::steady_clock::now() < deadline &&
           (all.size() < count || (still_delivering && still_delivering()))) {
      for (IngestOutcome& o : watcher.poll(100ms)) all.push_back(std::move(o));
    }
    return all;
  }
  void expect_synced_to_truth(const IngestOutcome& o) {
    char folder[32];
    std::snprintf(folder, sizeof folder, "S01_L%03d_T%02d", o.line, o.take);
    nlohmann::json truth =
        nlohmann::json::parse(read_file(path("drop") + "/" + folder + "/truth.json"));
    for (const IngestedStream& s : o.streams) {
      const double expected = truth["streams"][std::string(kStreamKindNames[s.kind])]["offset_s"];
      EXPECT_NEAR(s.placement.offset_s, expected,
                  s.kind == StreamKind::audio || s.kind == StreamKind::video ? 0.001 : 0.5 / 120)
          << o.take_name << " " << kStreamKindNames[s.kind];
    }
  }
  std::optional<store::Store> store_;
  std::vector<std::string> errors;
};

TEST_F(DropFolderTest, RealtimeSessionIsIngestedOnceAsEachTakeCompletes) {
  DropFolderWatcher watcher(*store_, options(), log());
  // The recorders are other programs: `swh simulate --realtime` delivers each take's files,
  // growing while they are written (about 0.7 s a take at 8 times capture pace). A program,
  // not a thread of this one: the simulator forks espeak-ng, which a threaded process must not.
  swh::testing::Program recorder({SWH_BINARY, "simulate", "--grammar",
                                  SWH_PROJECT_FIXTURES "/grammars/tutor.grammar", "--out",
                                  path("drop"), "--realtime", "--speed", "8"});
  std::vector<IngestOutcome> done = poll_until(watcher, 4, [&] { return recorder.running(); });
  const swh::testing::ProgramResult delivered = recorder.wait();
  EXPECT_EQ(delivered.exit_code, 0) << delivered.err;
  for (IngestOutcome& o : watcher.poll(500ms))
    done.push_back(std::move(o));                 // nothing more may come
  EXPECT_TRUE(errors.empty()) << errors.front();  // never tried on a half-written take
  ASSERT_EQ(done.size(), 4u);
  for (const IngestOutcome& o : done) {
    EXPECT_EQ(o.change, TakeChange::added) << o.take_name;
    EXPECT_EQ(o.version, 1);
    EXPECT_EQ(o.streams.size(), 4u);
    EXPECT_FALSE(o.flagged);
    expect_synced_to_truth(o);
  }
  store::SessionStatus status = store::session_status(*store_, "day1");
  EXPECT_EQ(status.lines_with_takes(), 4);
  EXPECT_EQ(status.take_count(), 4);
}

TEST_F(DropFolderTest, PicksUpWhatArrivedWhileDownAndNeverIngestsTwice) {
  const std::string& made = swh::testing::simulated_session();
  fs::create_directories(path("drop"));
  for (const char* take : {"S01_L001_T01", "S01_L002_T01"})
    fs::copy(made + "/" + take, path("drop") + "/" + take);
  {
    DropFolderWatcher first(*store_, options(), log());
    EXPECT_EQ(poll_until(first, 2).size(), 2u);
  }
  // While no watcher runs, the rest of the session arrives.
  for (const char* take : {"S01_L003_T01", "S01_L004_T01"})
    fs::copy(made + "/" + take, path("drop") + "/" + take);
  DropFolderWatcher second(*store_, options(), log());
  std::vector<IngestOutcome> done = poll_until(second, 2);
  for (IngestOutcome& o : second.poll(1500ms)) done.push_back(std::move(o));
  ASSERT_EQ(done.size(), 2u);
  EXPECT_EQ(done[0].take_name, "L003_T01");
  EXPECT_EQ(done[1].take_name, "L004_T01");
  EXPECT_EQ(second.takes_ingested(), 2u);
  store::SessionRecord session = *store_->catalog().sessions().find("day1");
  EXPECT_EQ(store_->catalog().takes().all(session.id).size(), 4u);  // one version each
  EXPECT_TRUE(errors.empty());
}

// The store's disk fills on a capture day: the watcher keeps running, says so in its status
// (systemd's STATUS= and `swh session status`), leaves nothing half-registered, and ingests
// the takes that waited once there is space.
TEST_F(DropFolderTest, WaitsOutAFullDiskAndGoesOn) {
  swh::testing::SmallDisk disk(path("disk"), "6m");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs CAP_SYS_ADMIN): skipped";
  store::Store small = store::Store::open(path("disk") + "/store", store::Store::Mode::create);
  store::SessionSpec spec;
  spec.name = "day1";
  spec.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  spec.mocap_origin = "00:00:00:00";
  spec.drop_folder = path("drop");
  store::create_session(small, spec);
  const std::string& made = swh::testing::simulated_session();
  fs::create_directories(path("drop"));
  for (const char* take : {"S01_L001_T01", "S01_L002_T01", "S01_L003_T01"})
    fs::copy(made + "/" + take, path("drop") + "/" + take);
  DropFolderOptions o = options();
  std::vector<std::string> statuses;
  o.on_status = [&](const std::string& s) { statuses.push_back(s); };
  DropFolderWatcher watcher(small, o, log());
  std::vector<IngestOutcome> done = poll_until(watcher, 1);
  for (int round = 0; round < 20; ++round)
    for (IngestOutcome& out : watcher.poll(100ms)) done.push_back(std::move(out));
  EXPECT_EQ(done.size(), 1u) << "one take fits on the disk";
  ASSERT_FALSE(statuses.empty());
  EXPECT_EQ(statuses.back().rfind("waiting: ", 0), 0u) << statuses.back();
  EXPECT_TRUE(statuses.back().find("No space left on device") != std::string::npos ||
              statuses.back().find("the disk holding the database is full") != std::string::npos)
      << statuses.back();
  EXPECT_TRUE(small.check(true).sound()) << "nothing half-registered";

  ASSERT_TRUE(disk.resize("64m"));
  for (IngestOutcome& out : poll_until(watcher, 2)) done.push_back(std::move(out));
  EXPECT_EQ(done.size(), 3u);
  EXPECT_EQ(statuses.back(), "idle: 3 takes ingested");
  EXPECT_TRUE(small.check(true).sound());
  EXPECT_TRUE(errors.empty()) << "a full disk is waited out, not an error: " << errors.front();
}

TEST_F(DropFolderTest, FlatDeliveryIsGroupedByName) {
  const std::string& made = swh::testing::simulated_session();
  fs::create_directories(path("drop"));
  for (const auto& entry : fs::directory_iterator(made + "/S01_L002_T01"))
    if (entry.path().filename() != "truth.json")
      fs::copy(entry.path(), path("drop") + "/" + entry.path().filename().string());
  write("drop/notes.wav", "");  // named as media, but no take in its name
  std::vector<std::string> warnings;
  DropFolderWatcher watcher(*store_, options(), [&](LogLevel level, const std::string& text) {
    if (level == LogLevel::warning) warnings.push_back(text);
  });
  std::vector<IngestOutcome> done = poll_until(watcher, 1);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].take_name, "L002_T01");
  EXPECT_EQ(done[0].streams.size(), 4u);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("notes.wav"), std::string::npos);
}

TEST_F(DropFolderTest, ATakeFolderWithoutALineInItsNameIsHeard) {
  const std::string& made = swh::testing::simulated_session();
  fs::create_directories(path("drop/take17"));
  fs::copy_file(made + "/S01_L002_T01/S01_L002_T01.wav", path("drop/take17/recorder.wav"));
  DropFolderOptions o = options();
  align::Aligner aligner;  // the real one, as swh-ingestd hands it in
  o.guess_line = [&](const std::vector<std::string>& paths) {
    return align::guess_line(*store_, aligner, "day1", paths).line;
  };
  std::vector<std::string> infos;
  DropFolderWatcher watcher(*store_, o, [&](LogLevel level, const std::string& text) {
    if (level == LogLevel::info) infos.push_back(text);
    if (level == LogLevel::error) errors.push_back(text);
  });
  std::vector<IngestOutcome> done = poll_until(watcher, 1);
  ASSERT_EQ(done.size(), 1u) << (errors.empty() ? "" : errors.front());
  EXPECT_EQ(done[0].line, 2);
  EXPECT_EQ(done[0].take, 1) << "the line's next free take";
  EXPECT_TRUE(std::any_of(infos.begin(), infos.end(), [](const std::string& t) {
    return t.find("heard line 2") != std::string::npos;
  }));
}

TEST_F(DropFolderTest, SessionWithoutDropFolderIsRefused) {
  store::SessionSpec spec;
  spec.name = "nodrop";
  spec.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  store::create_session(*store_, spec);
  DropFolderOptions o = options();
  o.session = "nodrop";
  EXPECT_THROW(DropFolderWatcher watcher(*store_, o, log()), Error);
  o.session = "absent";
  EXPECT_THROW(DropFolderWatcher watcher(*store_, o, log()), Error);
}

}  // namespace
}  // namespace swh::ingest
