// The swh program as a user runs it: output, JSON, exit codes and error messages.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/run_program.hpp"
#include "support/temp_folder.hpp"

namespace {

struct CommandResult {
  int exit_code;
  std::string out;
  std::string err;
};

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Runs swh with the arguments, each single-quoted for the shell.
CommandResult swh(std::initializer_list<std::string> args) {
  static int counter = 0;
  std::filesystem::path dir = std::filesystem::temp_directory_path();
  std::string stem = "swh_cli_test_" + std::to_string(::getpid()) + "_" + std::to_string(++counter);
  std::filesystem::path out = dir / (stem + ".out"), err = dir / (stem + ".err");
  std::string command = "'" SWH_BINARY "'";
  for (const std::string& arg : args) command += " '" + arg + "'";
  command += " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  int status = std::system(command.c_str());
  CommandResult run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return run;
}

TEST(Cli, TimecodeToFrames) {
  CommandResult r = swh({"timecode", "01:00:00;00", "--rate", "29.97df", "--to", "frames"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "107892\n");
}

TEST(Cli, FramesToTimecodeAndSeconds) {
  EXPECT_EQ(swh({"timecode", "107892", "--rate", "29.97df", "--to", "timecode"}).out,
            "01:00:00;00\n");
  EXPECT_EQ(swh({"timecode", "107892", "--rate", "29.97df", "--to", "seconds"}).out, "3599.9964\n");
  EXPECT_EQ(
      swh({"timecode", "3917280000", "--from", "samples", "--rate", "25", "--to", "timecode"}).out,
      "22:40:10:00\n");
}

TEST(Cli, AllUnitsAsText) {
  CommandResult r = swh({"timecode", "00:10:00;00", "--rate", "29.97df"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frames    17982"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rate      29.97df (30000/1001 fps)"), std::string::npos) << r.out;
}

TEST(Cli, Json) {
  CommandResult r =
      swh({"timecode", "2589410", "--rate", "29.97df", "--json", "--sample-rate", "44100"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["timecode"], "00:00:00;02");
  EXPECT_EQ(j["day"], 1);
  EXPECT_EQ(j["frames"], 2589410);
  EXPECT_EQ(j["rate"], "29.97df");
  EXPECT_EQ(j["fps"], "30000/1001");
  EXPECT_EQ(j["drop_frame"], true);
  EXPECT_EQ(j["sample_rate"], 44100);
  EXPECT_EQ(j["seconds_exact"], "259199941/3000");  // 2589410 × 1001/30000
}

TEST(Cli, NonexistentDropFrameLabelIsExitOne) {
  CommandResult r = swh({"timecode", "00:01:00;00", "--rate", "29.97df"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the label after 00:00:59;29 is 00:01:00;02"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("swh: error:"), std::string::npos) << r.err;
}

TEST(Cli, ErrorsAsJson) {
  CommandResult r = swh({"timecode", "00:00:00:99", "--rate", "25", "--json"});
  EXPECT_EQ(r.exit_code, 1);
  nlohmann::json j = nlohmann::json::parse(r.err);
  EXPECT_EQ(j["error"]["code"], "parse_error");
  EXPECT_EQ(j["error"]["where"]["column"], 10);
  EXPECT_NE(j["error"]["message"].get<std::string>().find("frames run 00–24"), std::string::npos);
}

TEST(Cli, AmbiguousRateSaysWhatToWrite) {
  CommandResult r = swh({"timecode", "01:00:00;00", "--rate", "29.97"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("write 29.97df or 29.97ndf"), std::string::npos) << r.err;
}

TEST(Cli, UsageErrorsAreExitTwo) {
  EXPECT_EQ(swh({"timecode", "01:00:00:00"}).exit_code, 2) << "--rate is required";
  EXPECT_EQ(swh({"timecode", "1", "--rate", "25", "--to", "minutes"}).exit_code, 2);
  EXPECT_EQ(swh({"no-such-command"}).exit_code, 2);
  EXPECT_EQ(swh({}).exit_code, 2);
}

TEST(Cli, HelpHasExamplesAndVersionPrints) {
  CommandResult help = swh({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Examples:"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("timecode"), std::string::npos);
  CommandResult sub = swh({"timecode", "--help"});
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.out.find("swh timecode 01:00:00;00 --rate 29.97df --to frames"), std::string::npos)
      << sub.out;
  CommandResult version = swh({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("swh ", 0), 0u) << version.out;
}

}  // namespace

namespace {

const std::string kTutor = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
const std::string kKitchen = SWH_PROJECT_FIXTURES "/grammars/kitchen.grammar";
const std::string kKitchenContexts = SWH_PROJECT_FIXTURES "/grammars/kitchen-contexts.jsonl";

class CliFiles : public swh::testing::TempFolderTest {};

TEST_F(CliFiles, GrammarCheckReportsOkOrEveryProblem) {
  CommandResult ok = swh({"grammar", "check", kTutor});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("ok: 12 productions, 8 nonterminals, 16 utterances, 7 phrases"),
            std::string::npos)
      << ok.out;
  std::string bad = write("bad.grammar", "Start -> A\nA -> b C\nC -> A d\nLost -> x\n");
  CommandResult r = swh({"grammar", "check", bad});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(bad + ":3:6: error: recursion: A -> C -> A"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(bad + ":4:1: warning: 'Lost' is never used"), std::string::npos) << r.out;
  nlohmann::json j = nlohmann::json::parse(swh({"grammar", "check", bad, "--json"}).out);
  EXPECT_EQ(j["ok"], false);
  EXPECT_GE(j["errors"].get<int>(), 1);
  EXPECT_EQ(j["diagnostics"][0]["line"], 1);
}

TEST_F(CliFiles, GrammarNetworkAsTableJsonDotAndSvg) {
  CommandResult table = swh({"grammar", "network", kTutor});
  EXPECT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("4 states, 7 phrases, 1 empty edge(s)"), std::string::npos);
  EXPECT_NE(table.out.find("you still were too quick"), std::string::npos);
  nlohmann::json j = nlohmann::json::parse(swh({"grammar", "network", kTutor, "--json"}).out);
  EXPECT_EQ(j["edges"].size(), 8u);
  EXPECT_EQ(j["states"], 4);
  CommandResult dot = swh({"grammar", "network", kTutor, "--dot"});
  EXPECT_EQ(dot.out.rfind("digraph network {", 0), 0u);
  EXPECT_NE(dot.out.find("POINT-SIZE"), std::string::npos) << "functions in a smaller font";
  if (std::system("command -v dot >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "Graphviz is not installed";
  CommandResult svg = swh({"grammar", "network", kTutor, "--svg", path("tutor.svg")});
  EXPECT_EQ(svg.exit_code, 0) << svg.err;
  EXPECT_NE(slurp(path("tutor.svg")).find("<svg"), std::string::npos);
  // A path with a quote and a command in it is a path: no shell reads it.
  const std::string odd = path("it's; touch pwned.svg");
  const swh::testing::ProgramResult quoted =
      swh::testing::run_program({SWH_BINARY, "grammar", "network", kTutor, "--svg", odd});
  EXPECT_EQ(quoted.exit_code, 0) << quoted.err;
  EXPECT_NE(slurp(odd).find("<svg"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists("pwned.svg"));
  EXPECT_FALSE(std::filesystem::exists(path("pwned.svg")));
  // A folder that is not there is the operator's to mend (4), not a missing Graphviz (6).
  CommandResult nowhere = swh({"grammar", "network", kTutor, "--svg", path("no/such/t.svg")});
  EXPECT_EQ(nowhere.exit_code, 4) << nowhere.err;
  EXPECT_NE(nowhere.err.find(path("no/such/t.svg")), std::string::npos) << nowhere.err;
}

TEST_F(CliFiles, GrammarCountWithContexts) {
  CommandResult r = swh({"grammar", "count", kKitchen, "--context", kKitchenContexts, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["utterances"], "68544");
  EXPECT_EQ(j["phrases"], 47);
  EXPECT_EQ(j["contexts"].size(), 57u);
  CommandResult text = swh({"grammar", "count", kTutor});
  EXPECT_NE(text.out.find("utterances         16"), std::string::npos) << text.out;
}

TEST_F(CliFiles, GrammarScriptForPerformerAndUnitSpec) {
  CommandResult r = swh({"grammar", "script", kTutor});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* number : {"\n  1  on that run | ", "\n  4  on that run | "}) {
    EXPECT_NE(r.out.find(number), std::string::npos) << r.out;
  }
  EXPECT_EQ(r.out.find("\n  5  "), std::string::npos) << r.out;
  CommandResult csv =
      swh({"grammar", "script", kTutor, "-k", "2", "--format", "csv", "-o", path("spec.csv")});
  EXPECT_EQ(csv.exit_code, 0) << csv.err;
  std::string spec = slurp(path("spec.csv"));
  EXPECT_EQ(std::count(spec.begin(), spec.end(), '\n'), 1 + 8 * 3) << spec;
  nlohmann::json j =
      nlohmann::json::parse(swh({"grammar", "script", kTutor, "--json", "--seed", "5"}).out);
  EXPECT_EQ(j["line_count"], 4);
  EXPECT_EQ(j["seed"], 5);
  EXPECT_EQ(swh({"grammar", "script", kTutor, "-k", "0"}).exit_code, 2);
}

TEST_F(CliFiles, GrammarGenerateListsSamplesAndExplains) {
  std::string early = write("early.json", R"({"contrastive": true, "type": "action-error",
    "error-type": "early", "error-action": "grab", "info": "a", "prev-info": "a"})");
  CommandResult r = swh({"grammar", "generate", kTutor, "-c", early});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(": 4 utterance(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  on that run | you still were too quick | to grab the board\n"),
            std::string::npos);
  nlohmann::json sampled = nlohmann::json::parse(
      swh({"grammar", "generate", kTutor, "-c", early, "--sample", "3", "--seed", "2", "--json"})
          .out);
  EXPECT_EQ(sampled["utterances"].size(), 3u);
  EXPECT_EQ(sampled["count"], "4");
  std::string sideways =
      write("sideways.json",
            R"({"type": "action-error", "error-type": "sideways", "error-action": "grab"})");
  CommandResult none = swh({"grammar", "generate", kTutor, "-c", sideways});
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.out.find("fails error-type(cxt) = late (line 16): error-type is \"sideways\""),
            std::string::npos)
      << none.out;
  std::string broken = write("broken.json", "{\"type\": \n  \"late\",, }");
  CommandResult bad = swh({"grammar", "generate", kTutor, "-c", broken});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find(broken + ": line 2"), std::string::npos) << bad.err;
}

TEST(Cli, GrammarFileMissingIsExitThree) {
  CommandResult r = swh({"grammar", "count", "/nonexistent.grammar"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("/nonexistent.grammar: no such file"), std::string::npos) << r.err;
}

}  // namespace

namespace {

TEST(Cli, ProbeDescribesFilesAndKeepsGoingPastFailures) {
  const std::string c3d = SWH_SHARED_FIXTURES "/c3d/Eb015sr.c3d";
  if (!std::filesystem::exists(c3d)) GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  CommandResult text = swh({"probe", c3d});
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("C3D (SGI/MIPS, float)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("markers   26 × 50 Hz, 450 frames, 9.000 s"), std::string::npos)
      << text.out;
  CommandResult both = swh({"probe", "/nonexistent.c3d", c3d, "--json"});
  EXPECT_EQ(both.exit_code, 3);
  nlohmann::json j = nlohmann::json::parse(both.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["error"]["code"], "not_found");
  EXPECT_EQ(j[1]["streams"][1]["channels"], 16);
  EXPECT_TRUE(j[1]["start_timecode"].is_null());
}

TEST(Cli, AlignFileAsJsonAndExitCodes) {
  const std::string file =
      "/usr/share/pocketsphinx/test/data/librivox/sense_and_sensibility_01_austen_64kb-0880.wav";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "pocketsphinx-testdata is absent: skipped";
  CommandResult right =
      swh({"align", file, "--text", "He was not an ill-disposed young man.", "--json"});
  ASSERT_EQ(right.exit_code, 0) << right.err;
  nlohmann::json j = nlohmann::json::parse(right.out);
  EXPECT_EQ(j["suspect"], false);
  ASSERT_EQ(j["words"].size(), 7u) << "ill-disposed is one written word, said as its parts";
  EXPECT_EQ(j["words"][4]["pronunciation"], "IH L D IH S P OW Z D");
  EXPECT_TRUE(j["generated_pronunciations"].empty());
  EXPECT_EQ(j["words"][0]["display"], "He");
  EXPECT_LT(j["words"][0]["start_s"].get<double>(), j["words"][0]["end_s"].get<double>());
  CommandResult misread = swh({"align", file, "--text", "he was not an ill disposed old man"});
  EXPECT_EQ(misread.exit_code, 5) << misread.out;
  EXPECT_NE(misread.out.find("\"old\" said otherwise, most likely"), std::string::npos)
      << misread.out;
  EXPECT_EQ(swh({"align", "/nonexistent.wav", "--text", "hello"}).exit_code, 3);
  EXPECT_EQ(swh({"align", file}).exit_code, 2) << "no text and no session is a usage error";
}

TEST(Cli, PitchTableJsonAndOptions) {
  const std::string file =
      "/usr/share/pocketsphinx/test/data/librivox/sense_and_sensibility_01_austen_64kb-0880.wav";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "pocketsphinx-testdata is absent: skipped";
  CommandResult json = swh({"pitch", file, "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_DOUBLE_EQ(j["time_step_s"].get<double>(), 0.01);
  std::size_t voiced = 0;
  for (const nlohmann::json& f : j["frames"]) {
    const double f0 = f["f0_hz"];
    if (f0 > 0) {
      ++voiced;
      EXPECT_GT(f0, 70) << "near the 75 Hz floor at most";
      EXPECT_LT(f0, 600);
    }
  }
  EXPECT_GT(voiced, 100u) << "a man reading";
  CommandResult table = swh({"pitch", file, "--time-step", "0.005"});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_EQ(table.out.rfind("# time_s", 0), 0u);
  const auto rows = static_cast<std::size_t>(std::count(table.out.begin(), table.out.end(), '\n'));
  EXPECT_NEAR(static_cast<double>(rows - 1), 2.0 * static_cast<double>(j["frames"].size()), 3);
  EXPECT_EQ(swh({"pitch", file, "--floor", "400", "--ceiling", "100"}).exit_code, 1);
  EXPECT_EQ(swh({"pitch", file, "--channel", "2"}).exit_code, 2);
  EXPECT_EQ(swh({"pitch", "/nonexistent.wav"}).exit_code, 3);
  const CommandResult folder = swh({"pitch", std::filesystem::path(file).parent_path().string()});
  EXPECT_EQ(folder.exit_code, 4);
  EXPECT_NE(folder.err.find("is a folder"), std::string::npos) << folder.err;
  EXPECT_EQ(swh({"pitch", "--help"}).exit_code, 0);
}

TEST(Cli, GesturesOfAMotionFile) {
  const std::string file = "/usr/share/doc/dart/data/c3d/nick_freeform_001.c3d";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "dart-doc is absent: skipped";
  CommandResult r = swh({"gestures", file, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["hands"].size(), 2u);
  EXPECT_EQ(j["hands"][0]["points"].size(), 5u);
  EXPECT_FALSE(j["gaps"].empty()) << "6.6% of its marker samples are occluded";
  ASSERT_FALSE(j["gestures"].empty());
  for (const nlohmann::json& g : j["gestures"]) {
    EXPECT_LE(g["stroke"][0].get<double>(), g["stroke_peak_s"].get<double>());
    EXPECT_GE(g["stroke"][1].get<double>(), g["stroke_peak_s"].get<double>());
  }
  CommandResult named = swh({"gestures", file, "--left-hand", "Nick01:LOWR", "--json"});
  ASSERT_EQ(named.exit_code, 0) << named.err;
  EXPECT_EQ(nlohmann::json::parse(named.out)["hands"][0]["points"].size(), 1u);
  EXPECT_EQ(swh({"gestures", file, "--left-hand", "NoSuchMarker"}).exit_code, 1);
  const std::string audio =
      "/usr/share/pocketsphinx/test/data/librivox/sense_and_sensibility_01_austen_64kb-0880.wav";
  if (std::filesystem::exists(audio)) {
    EXPECT_EQ(swh({"gestures", audio}).exit_code, 6);
  }
}

}  // namespace
