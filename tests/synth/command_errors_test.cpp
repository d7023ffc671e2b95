// Every error path of the commands a game's developer runs on a unit database (db build, db info,
// validate, synth, synth plan, synth batch, preview, serve) ends in the exit code docs/cli.md
// gives it and a message, never in an internal error (70); what was there before is kept.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/file.hpp"
#include "support/run_program.hpp"
#include "support/temp_folder.hpp"
#include "support/tutor_units.hpp"

namespace {

namespace fs = std::filesystem;
using swh::testing::ProgramResult;
using swh::testing::tutor_units;

const char* kContext =
    R"({"type": "action-error", "error-type": "late", "error-action": "grab", "info": "board",
        "prev-info": "speed"})";

class CommandErrors : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    if (tutor_units().empty()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  }

  // Runs swh and checks its exit code and that it said why on standard error.
  static ProgramResult expect_exit(int code, std::vector<std::string> args) {
    args.insert(args.begin(), SWH_BINARY);
    ProgramResult r = swh::testing::run_program(args);
    std::string command;
    for (const std::string& a : args) command += " " + a;
    EXPECT_EQ(r.exit_code, code) << command << "\n" << r.err;
    if (code != 0) {
      // Usage errors name the option in CLI11's words; the rest are swh's "error: ...".
      EXPECT_FALSE(r.err.empty()) << command;
      if (code != 2) {
        EXPECT_NE(r.err.find("error: "), std::string::npos) << command << "\n" << r.err;
      }
      EXPECT_EQ(r.err.find("internal error"), std::string::npos) << command << "\n" << r.err;
    }
    return r;
  }

  static std::string store() { return (fs::path(tutor_units()).parent_path() / "store").string(); }
};

TEST_F(CommandErrors, DbBuildKeepsWhatItWouldReplaceAndNamesWhatIsMissing) {
  const std::string catalog = store() + "/catalog.sqlite";
  const std::string before = swh::read_file(catalog);
  ProgramResult r = expect_exit(5, {"db", "build", "--out", catalog, "--store", store()});
  EXPECT_NE(r.err.find("not a unit database"), std::string::npos) << r.err;
  EXPECT_EQ(swh::read_file(catalog), before) << "a mistyped --out loses nothing";
  const std::string wav = path("take.wav");
  swh::write_file(wav, "RIFF....WAVE");
  expect_exit(5, {"db", "build", "--out", wav, "--store", store()});
  EXPECT_EQ(swh::read_file(wav), "RIFF....WAVE");

  expect_exit(4, {"db", "build", "--out", path("no/such/folder/units.sqlite"), "--store", store()});
  expect_exit(3, {"db", "build", "--out", path("u.sqlite"), "--store", store(), "-s", "nope"});
  expect_exit(3, {"db", "build", "--out", path("u.sqlite"), "--store", store(), "--grammar",
                  path("none.grammar")});
  expect_exit(3, {"db", "build", "--out", path("u.sqlite"), "--store", path("no-store")});
  expect_exit(2, {"db", "build", "--store", store()});
  // An empty file (a `touch`) and a unit database are what a build may replace.
  swh::write_file(path("empty.sqlite"), "");
  expect_exit(0, {"db", "build", "--out", path("empty.sqlite"), "--store", store()});
  expect_exit(0, {"db", "build", "--out", path("empty.sqlite"), "--store", store()});
}

TEST_F(CommandErrors, DbInfoAndValidateTellMissingForeignAndOtherVersions) {
  const std::string catalog = store() + "/catalog.sqlite";
  for (const char* command : {"info", "validate"}) {
    const bool info = std::string(command) == "info";
    auto args = [&](const std::string& file) {
      return info ? std::vector<std::string>{"db", "info", file}
                  : std::vector<std::string>{"validate", "--db", file};
    };
    expect_exit(3, args(path("absent.sqlite")));
    expect_exit(1, args(catalog));
    swh::write_file(path("text.sqlite"), "not a database at all\n");
    expect_exit(1, args(path("text.sqlite")));
    // SQLite's header keeps the schema version at byte 60, big-endian.
    std::string other = swh::read_file(tutor_units());
    other[60] = 0, other[61] = 0, other[62] = 0x03, other[63] = static_cast<char>(0xE7);
    swh::write_file(path("v999.sqlite"), other);
    ProgramResult r = expect_exit(6, args(path("v999.sqlite")));
    EXPECT_NE(r.err.find("schema version 999"), std::string::npos) << r.err;
  }
}

TEST_F(CommandErrors, SynthPlanAndBatchSayWhatIsWrongWithTheirInput) {
  const std::string db = tutor_units();
  expect_exit(2, {"synth", "-c", kContext});
  expect_exit(2, {"synth", "--db", db});
  expect_exit(1, {"synth", "--db", db, "-c", "{bad", "--out", path("u")});
  expect_exit(3, {"synth", "--db", db, "-c", R"({"type": "x"})", "--out", path("u")});
  expect_exit(3, {"synth", "--db", path("absent.sqlite"), "-c", kContext, "--out", path("u")});
  expect_exit(1, {"synth", "--db", store() + "/catalog.sqlite", "-c", kContext});
  expect_exit(1, {"synth", "--db", db, "-c", kContext, "--strategy", "greedy"});
  // The output folder cannot be made: a file stands in its way.
  swh::write_file(path("a-file"), "kept");
  ProgramResult r = expect_exit(4, {"synth", "--db", db, "-c", kContext, "--out", path("a-file")});
  EXPECT_NE(r.err.find(path("a-file")), std::string::npos) << r.err;
  expect_exit(4, {"synth", "--db", db, "-c", kContext, "--out", path("a-file/u1")});
  EXPECT_EQ(swh::read_file(path("a-file")), "kept");

  expect_exit(3, {"synth", "plan", "--db", db, "-c", R"({"type": "x"})"});
  expect_exit(1, {"synth", "plan", "--db", db, "-c", "{\"type\": "});
  expect_exit(3, {"synth", "batch", "--db", db, "--contexts", path("none.jsonl")});
  swh::write_file(path("bad.jsonl"), std::string(kContext) + "\n{bad\n");
  expect_exit(1, {"synth", "batch", "--db", db, "--contexts", path("bad.jsonl")});
}

TEST_F(CommandErrors, PreviewRefusesFoldersThatAreNotAnUtterance) {
  expect_exit(0, {"synth", "--db", tutor_units(), "-c", kContext, "--out", path("u")});
  expect_exit(3, {"preview", path("absent")});
  expect_exit(2, {"preview", path("u"), "--width", "641"});
  expect_exit(2, {"preview", path("u"), "--height", "0"});
  expect_exit(2, {"preview", path("u"), "--fps", "0"});
  expect_exit(4, {"preview", path("u"), "--out", path("no/such/folder/u.mp4")});
  fs::copy(path("u"), path("v"));
  swh::write_file(path("v/utterance.json"), "{bad");
  expect_exit(1, {"preview", path("v")});
  swh::write_file(path("v/utterance.json"), R"({"phrases": []})");
  expect_exit(1, {"preview", path("v")});
  EXPECT_FALSE(fs::exists(path("v/utterance.mp4"))) << "nothing half-written is left";
  fs::remove(path("v/utterance.bvh"));
  expect_exit(3, {"preview", path("v")});
}

// The score of the session the database was built from needs the simulator's folder.
TEST_F(CommandErrors, ScoreNeedsTheSessionAndTheSimulatedFolder) {
  const std::string sim = (fs::path(tutor_units()).parent_path() / "sim").string();
  ProgramResult r =
      expect_exit(0, {"score", "-s", "day1", "--truth", sim, "--store", store(), "--json"});
  const nlohmann::json score = nlohmann::json::parse(r.out);
  EXPECT_EQ(score["takes"], 8) << r.out;
  EXPECT_EQ(score["takes_without_truth"], 0) << r.out;
  expect_exit(3, {"score", "-s", "day1", "--truth", path("absent"), "--store", store()});
  swh::write_file(path("a-file"), "");
  expect_exit(3, {"score", "-s", "day1", "--truth", path("a-file"), "--store", store()});
  expect_exit(3, {"score", "-s", "nope", "--truth", sim, "--store", store()});
}

TEST_F(CommandErrors, ServeRefusesMissingFoldersAndTakenOrImpossiblePorts) {
  fs::create_directories(path("site"));
  expect_exit(3, {"serve", path("absent"), "--port", "0"});
  swh::write_file(path("a-file"), "");
  expect_exit(3, {"serve", path("a-file"), "--port", "0"});
  expect_exit(2, {"serve", path("site"), "--port", "65536"});
  expect_exit(2, {"serve", path("site"), "--port", "-1"});
  // A port this test holds is taken.
  const int held = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(held, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(held, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(held, 1), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(::getsockname(held, reinterpret_cast<sockaddr*>(&address), &length), 0);
  expect_exit(4, {"serve", path("site"), "--port", std::to_string(ntohs(address.sin_port))});
  ::close(held);
}

}  // namespace
