// The swh program as a user runs it: output, JSON, exit codes and error messages.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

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
