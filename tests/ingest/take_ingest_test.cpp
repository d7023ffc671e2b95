// The session store: content-addressed read-only media, ingest all or nothing, idempotent
// re-ingest, new versions, refused media leaving the store unchanged, real field-recorder files.
#include "ingest/take_ingest.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "core/file.hpp"
#include "core/sha256.hpp"
#include "store/session.hpp"
#include "support/simulated_session.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::ingest {
namespace {

namespace fs = std::filesystem;

// Everything a store holds, to compare before and after.
struct Snapshot {
  std::vector<std::string> files;
  std::vector<std::string> rows;
  bool operator==(const Snapshot&) const = default;
};

Snapshot snapshot(store::Store& store) {
  Snapshot s;
  for (const auto& entry : fs::recursive_directory_iterator(store.root())) {
    std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && !name.starts_with("catalog.sqlite"))
      s.files.push_back(entry.path().string());
  }
  std::sort(s.files.begin(), s.files.end());
  for (const char* table :
       {"sessions", "script_lines", "objects", "takes", "streams", "sync_results", "take_warnings",
        "pending_ingests", "source_files", "take_marks", "sync_overrides"}) {
    sqlite::Statement count =
        store.catalog().database().prepare(std::string("SELECT count(*) FROM ") + table);
    count.step();
    s.rows.push_back(std::string(table) + "=" + std::to_string(count.column_int(0)));
  }
  return s;
}

IngestRequest request(const std::string& session, std::vector<std::string> paths) {
  IngestRequest r;
  r.session = session;
  r.paths = std::move(paths);
  return r;
}

class StoreTest : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    swh::testing::TempFolderTest::SetUp();
    store_.emplace(store::Store::open(path("store"), store::Store::Mode::create));
  }
  store::Store& store() { return *store_; }
  std::optional<store::Store> store_;
};

TEST_F(StoreTest, ObjectsAreNamedByTheirHashAndReadOnly) {
  std::string file = write("a.wav", "not really audio, but bytes");
  store::StoredObject a = store().put(file);
  EXPECT_EQ(a.sha256, sha256_hex("not really audio, but bytes"));
  EXPECT_EQ(a.path, "objects/" + a.sha256.substr(0, 2) + "/" + a.sha256);
  EXPECT_FALSE(a.already_stored);
  struct stat st {};
  ASSERT_EQ(::stat(store().absolute(a.path).c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0444u);
  EXPECT_EQ(read_file(store().absolute(a.path)), "not really audio, but bytes");
  EXPECT_EQ(store::Store::hash_file(file), a.sha256);
  store::StoredObject again = store().put(write("b.wav", "not really audio, but bytes"));
  EXPECT_TRUE(again.already_stored);
  EXPECT_EQ(again.path, a.path);
  EXPECT_TRUE(fs::is_empty(path("store/partial")));
}

TEST_F(StoreTest, LocationFromFlagEnvironmentConfigOrDefault) {
  ::setenv("SWH_CONFIG", path("swh.conf").c_str(), 1);
  ::unsetenv("SWH_STORE");
  ::setenv("XDG_DATA_HOME", path("data").c_str(), 1);
  EXPECT_EQ(store::resolve_store_location(std::nullopt).root, path("data") + "/swh/store");
  write("swh.conf", "# the studio's store\nstore = /srv/swh/store  # on the RAID\n");
  store::StoreLocation from_config = store::resolve_store_location(std::nullopt);
  EXPECT_EQ(from_config.root, "/srv/swh/store");
  EXPECT_EQ(from_config.source, "config file " + path("swh.conf"));
  ::setenv("SWH_STORE", "/mnt/store", 1);
  EXPECT_EQ(store::resolve_store_location(std::nullopt).root, "/mnt/store");
  EXPECT_EQ(store::resolve_store_location(std::string("/x")).source, "--store");
  ::unsetenv("SWH_STORE");
  write("swh.conf", "\nstor = /srv\n");
  try {
    store::resolve_store_location(std::nullopt);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::parse_error);
    EXPECT_EQ(e.where().line, 2);
  }
  ::unsetenv("SWH_CONFIG");
  ::unsetenv("XDG_DATA_HOME");
  EXPECT_THROW(store::parse_store_config("store =\n", "c"), Error);
  EXPECT_THROW(store::parse_store_config("just words\n", "c"), Error);
  EXPECT_EQ(store::parse_store_config("store = /a\nstore = /b", "c"), "/b");
  EXPECT_FALSE(store::parse_store_config("# nothing set\n", "c"));
}

TEST_F(StoreTest, TheSessionsGrammarIsKeptWhenItsFileChanges) {
  const std::string original = read_file(SWH_PROJECT_FIXTURES "/grammars/tutor.grammar");
  const std::string grammar = write("tutor.grammar", original);
  store::SessionSpec spec;
  spec.name = "day1";
  spec.grammar = grammar;
  const store::SessionRecord session = store::create_session(store(), spec);
  write("tutor.grammar", original + "\n# edited after the session was recorded\n");
  EXPECT_EQ(store::session_grammar(store(), session), original);
  EXPECT_TRUE(store().check(true).sound());
  // A session of an older store, whose catalog has no copy: the file only while unchanged.
  store::SessionRecord older = session;
  older.grammar_sha256 = sha256_hex(read_file(grammar));
  EXPECT_EQ(store::session_grammar(store(), older), read_file(grammar));
  older.grammar_sha256 = std::string(64, '0');
  try {
    store::session_grammar(store(), older);
    FAIL() << "a changed grammar was taken for the session's";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::not_found);
    EXPECT_NE(e.message().find("has changed"), std::string::npos) << e.message();
  }
}

TEST_F(StoreTest, WithoutANameTheStoresOnlySessionIsMeant) {
  const auto refused = [&](Errc code) -> std::string {
    try {
      store::session_or_only(store(), "");
      ADD_FAILURE() << "a session was guessed";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), code) << e.what();
      return std::string(e.what());
    }
    return std::string();
  };
  refused(Errc::not_found);
  const std::string grammar =
      write("tutor.grammar", read_file(SWH_PROJECT_FIXTURES "/grammars/tutor.grammar"));
  store::SessionSpec spec;
  spec.grammar = grammar;
  spec.name = "day1";
  store::create_session(store(), spec);
  EXPECT_EQ(store::session_or_only(store(), "").name, "day1");
  spec.name = "day2";
  store::create_session(store(), spec);
  EXPECT_EQ(store::session_or_only(store(), "day2").name, "day2");
  EXPECT_NE(refused(Errc::invalid_argument).find("day1, day2"), std::string::npos);
  EXPECT_THROW(store::session_or_only(store(), "day3"), Error);
}

TEST_F(StoreTest, FoldersAreTakesAndLooseFilesOneMore) {
  fs::create_directories(path("L001_T01"));
  fs::create_directories(path("L002_T01"));
  const std::vector<std::vector<std::string>> takes =
      group_into_takes({path("a.wav"), path("L001_T01"), path("a.c3d"), path("L002_T01")});
  ASSERT_EQ(takes.size(), 3u);
  EXPECT_EQ(takes[0], std::vector<std::string>{path("L001_T01")});
  EXPECT_EQ(takes[1], std::vector<std::string>{path("L002_T01")});
  EXPECT_EQ(takes[2], (std::vector<std::string>{path("a.wav"), path("a.c3d")}));
  EXPECT_TRUE(group_into_takes({}).empty());
}

TEST_F(StoreTest, NameCarriesLineAndTake) {
  EXPECT_EQ(store::line_and_take_from_name("S01_L003_T02"), (std::pair{3, 2}));
  EXPECT_EQ(store::line_and_take_from_name("l12-t4.wav"), (std::pair{12, 4}));
  EXPECT_EQ(store::line_and_take_from_name("L5T1"), (std::pair{5, 1}));
  EXPECT_FALSE(store::line_and_take_from_name("A101_1.WAV"));
  EXPECT_FALSE(store::line_and_take_from_name("HELLO_TAKE"));
}

class IngestTest : public StoreTest {
 protected:
  void SetUp() override {
    StoreTest::SetUp();
    if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
    session_ = swh::testing::simulated_session();
    store::SessionSpec spec;
    spec.name = "day1";
    spec.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
    spec.mocap_origin = "00:00:00:00";
    store::create_session(store(), spec);
  }
  std::string take_folder(int line) const {
    char name[32];
    std::snprintf(name, sizeof name, "S01_L%03d_T01", line);
    return session_ + "/" + name;
  }
  // A copy of a take's folder to damage or change.
  std::string copy_of(int line) {
    fs::path to = path("copy") / fs::path(take_folder(line)).filename();
    fs::create_directories(to.parent_path());
    fs::copy(take_folder(line), to,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    return to.string();
  }
  std::string session_;
};

TEST_F(IngestTest, TakeFolderIsIngestedAndSynced) {
  IngestOutcome done = ingest_take(store(), request("day1", {take_folder(2)}));
  EXPECT_EQ(done.change, TakeChange::added);
  EXPECT_EQ(done.take_name, "L002_T01");
  EXPECT_EQ(done.line, 2);
  EXPECT_EQ(done.version, 1);
  ASSERT_EQ(done.streams.size(), 4u);
  EXPECT_FALSE(done.flagged);
  ASSERT_EQ(done.ignored.size(), 1u);
  EXPECT_EQ(done.ignored[0], "truth.json: not capture media");
  for (const IngestedStream& s : done.streams) {
    EXPECT_TRUE(s.new_file);
    EXPECT_EQ(s.sha256, store::Store::hash_file(take_folder(2) + "/" + s.file_name));
  }
  store::SessionStatus status = store::session_status(store(), "day1");
  EXPECT_EQ(status.lines_with_takes(), 1);
  EXPECT_EQ(status.lines[1].takes.size(), 1u);
  EXPECT_TRUE(status.lines[0].takes.empty());
  EXPECT_TRUE(store().check(true).sound());
}

TEST_F(IngestTest, SameFilesAgainChangeNothing) {
  ingest_take(store(), request("day1", {take_folder(1)}));
  Snapshot before = snapshot(store());
  IngestOutcome again = ingest_take(store(), request("day1", {take_folder(1)}));
  EXPECT_EQ(again.change, TakeChange::unchanged);
  EXPECT_EQ(again.version, 1);
  EXPECT_EQ(snapshot(store()), before);
}

TEST_F(IngestTest, DifferentFileUnderTheSameNameIsANewVersion) {
  ingest_take(store(), request("day1", {take_folder(1)}));
  std::string copy = copy_of(1);
  {
    // The same take re-recorded: the last sample of the WAV differs.
    std::fstream wav(copy + "/S01_L001_T01.wav", std::ios::in | std::ios::out | std::ios::binary);
    wav.seekp(-3, std::ios::end);
    wav.write("\x10\x20\x30", 3);
  }
  IngestOutcome second = ingest_take(store(), request("day1", {copy}));
  EXPECT_EQ(second.change, TakeChange::new_version);
  EXPECT_EQ(second.version, 2);
  ASSERT_FALSE(second.warnings.empty());
  EXPECT_NE(second.warnings[0].find("new version"), std::string::npos) << second.warnings[0];
  EXPECT_EQ(second.streams.size(), 4u);
  // Both versions are kept; the status shows the latest.
  store::SessionRecord session = *store().catalog().sessions().find("day1");
  EXPECT_EQ(store().catalog().takes().all(session.id).size(), 2u);
  EXPECT_EQ(store::session_status(store(), "day1").lines[0].takes[0].version, 2);
  EXPECT_EQ(store().catalog().files().objects().size(), 6u)
      << "five media files and the session's grammar";
  EXPECT_TRUE(store().check(true).sound());
}

TEST_F(IngestTest, TwoIngestsOfOneTakeAtOnceRegisterItOnce) {
  // As the daemon and an operator at the same moment: two connections, two threads.
  std::vector<IngestOutcome> outcomes(2);
  std::vector<std::string> failures;
  std::mutex lock;
  auto ingest = [&](std::size_t i) {
    try {
      store::Store own = store::Store::open(store().root(), store::Store::Mode::read_write);
      outcomes[i] = ingest_take(own, request("day1", {take_folder(4)}));
    } catch (const Error& e) {
      std::lock_guard<std::mutex> hold(lock);
      failures.push_back(e.what());
    }
  };
  std::thread a(ingest, 0), b(ingest, 1);
  a.join();
  b.join();
  ASSERT_TRUE(failures.empty()) << failures.front();
  std::multiset<TakeChange> changes = {outcomes[0].change, outcomes[1].change};
  EXPECT_EQ(changes, (std::multiset<TakeChange>{TakeChange::added, TakeChange::unchanged}));
  store::SessionRecord session = *store().catalog().sessions().find("day1");
  EXPECT_EQ(store().catalog().takes().all(session.id).size(), 1u);
  EXPECT_TRUE(store().check(true).sound());
}

TEST_F(IngestTest, FilesArrivingLaterJoinTheTake) {
  std::string folder = take_folder(3);
  IngestOutcome audio = ingest_take(store(), request("day1", {folder + "/S01_L003_T01.wav"}));
  EXPECT_EQ(audio.change, TakeChange::added);
  EXPECT_EQ(audio.streams.size(), 1u);
  IngestOutcome rest = ingest_take(store(), request("day1", {folder}));
  EXPECT_EQ(rest.change, TakeChange::extended);
  EXPECT_EQ(rest.version, 1);
  EXPECT_EQ(rest.streams.size(), 4u);
}

TEST_F(IngestTest, RefusalsLeaveTheStoreUnchanged) {
  ingest_take(store(), request("day1", {take_folder(1)}));
  Snapshot before = snapshot(store());
  auto refused = [&](const IngestRequest& request, Errc code, const std::string& words) {
    try {
      ingest_take(store(), request);
      ADD_FAILURE() << "ingested what it should refuse: " << words;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), code) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_EQ(snapshot(store()), before) << words;
  };
  IngestRequest unknown_line = request("day1", {take_folder(2)});
  unknown_line.line = 99;
  refused(unknown_line, Errc::invalid_argument, "line 99 is not in session day1's script");
  refused(request("day9", {take_folder(2)}), Errc::not_found, "no session \"day9\"");

  std::string truncated = copy_of(2);
  fs::resize_file(truncated + "/S01_L002_T01.c3d",
                  fs::file_size(truncated + "/S01_L002_T01.c3d") / 2);
  // A short file may still be being written: refused until the operator accepts it.
  refused(request("day1", {truncated}), Errc::conflict, "the file is short: it lacks");
  std::string short_wav = copy_of(3);
  fs::resize_file(short_wav + "/S01_L003_T01.wav",
                  fs::file_size(short_wav + "/S01_L003_T01.wav") - 1000);
  refused(request("day1", {short_wav}), Errc::conflict, "but only");
  std::string broken_video = copy_of(4);
  fs::resize_file(broken_video + "/S01_L004_T01_cam.mov", 20000);
  refused(request("day1", {broken_video}), Errc::format_error, "S01_L004_T01_cam.mov");

  // This take's audio with another take's markers.
  IngestRequest mixed =
      request("day1", {take_folder(2) + "/S01_L002_T01.wav", take_folder(4) + "/S01_L004_T01.c3d"});
  refused(mixed, Errc::invalid_argument, "do not overlap");
  IngestRequest unnamed = request("day1", {take_folder(2) + "/S01_L002_T01.wav"});
  fs::copy_file(take_folder(2) + "/S01_L002_T01.wav", path("recording.wav"));
  unnamed.paths = {path("recording.wav")};
  refused(unnamed, Errc::invalid_argument, "which script line");
}

TEST_F(IngestTest, OperatorOverrideAndMarksAreKept) {
  ingest_take(store(), request("day1", {take_folder(1)}));
  override_sync(store(), "day1", "L001_T01", "video", 0.25, 0, "ana", "clapperboard at 1 s");
  mark_take(store(), "day1", "L001_T01", store::TakeMark::bad, "coughed", "ana");
  store::SessionStatus status = store::session_status(store(), "day1");
  const store::TakeStatus& take = status.lines[0].takes[0];
  EXPECT_EQ(take.mark, store::TakeMark::bad);
  auto video =
      std::find_if(take.streams.begin(), take.streams.end(),
                   [](const store::StreamStatus& s) { return s.kind == StreamKind::video; });
  ASSERT_NE(video, take.streams.end());
  EXPECT_DOUBLE_EQ(video->offset_s, 0.25);
  EXPECT_NE(video->method.find("operator override by ana"), std::string::npos);
  EXPECT_THROW(override_sync(store(), "day1", "L001_T01", "hologram", 0, 0, "ana", ""), Error);
  EXPECT_THROW(mark_take(store(), "day1", "L009_T01", store::TakeMark::good, "", "ana"), Error);
}

// Real field recorders' Broadcast WAVs: placed by their bext TimeReference at their iXML rate,
// or, without timecode, ingested and said to have none.
TEST_F(StoreTest, RealBroadcastWavs) {
  const std::string bwf = SWH_SHARED_FIXTURES "/bwf";
  if (!fs::exists(bwf)) GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  store::SessionSpec spec;
  spec.name = "field";
  spec.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  spec.timecode_rate = "23.976";
  store::create_session(store(), spec);
  IngestRequest a101 = request("field", {bwf + "/sounddevices_A101_1.WAV"});
  a101.line = 1;
  a101.take = 1;
  IngestOutcome done = ingest_take(store(), a101);
  ASSERT_EQ(done.streams.size(), 1u);
  ASSERT_TRUE(done.streams[0].placement.time_of_day_s);
  EXPECT_DOUBLE_EQ(*done.streams[0].placement.time_of_day_s, 2190940753.0 / 48000);
  std::vector<store::StreamRecord> streams = store().catalog().streams().of_take(done.take_id);
  EXPECT_EQ(streams[0].start_timecode, "12:39:59:00 at 23.976");
  EXPECT_NE(streams[0].timecode_source.find("bext TimeReference"), std::string::npos);

  IngestRequest silent = request("field", {bwf + "/sound_grinder_pro_new_camera_bumb_1.wav"});
  silent.line = 2;
  silent.take = 1;
  IngestOutcome none = ingest_take(store(), silent);
  EXPECT_FALSE(none.streams[0].placement.time_of_day_s);
  EXPECT_DOUBLE_EQ(none.streams[0].placement.confidence, 0.5);
  EXPECT_NE(none.streams[0].placement.note.find("no"), std::string::npos);
  EXPECT_TRUE(store().check(true).sound());
}

}  // namespace
}  // namespace swh::ingest
