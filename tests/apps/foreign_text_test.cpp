// Files whose texts are not UTF-8, as other labs write them (a marker or joint named in Latin-1,
// a bext description in Windows-1252): every command describes them, as JSON too, with the
// characters the lab typed and a warning that says where; none ends in an internal error or an
// abort. Each file is a real recording with a few bytes changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/run_program.hpp"
#include "support/temp_folder.hpp"

namespace {

using swh::testing::ProgramResult;
using swh::testing::run_program;

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

class ForeignText : public swh::testing::TempFolderTest {
 protected:
  // A copy of `original` with the first `from` after byte `after` written as `to`.
  std::string changed_copy(const std::string& original, const std::string& from,
                           const std::string& to, std::size_t after, const std::string& name) {
    std::string bytes = bytes_of(original);
    const std::size_t at = bytes.find(from, after);
    EXPECT_NE(at, std::string::npos) << from << " is not in " << original;
    if (at != std::string::npos) bytes.replace(at, from.size(), to);
    return write(name, bytes);
  }

  static ProgramResult swh(std::vector<std::string> args) {
    args.insert(args.begin(), SWH_BINARY);
    return run_program(args);
  }
};

TEST_F(ForeignText, C3dMarkerLabelInLatin1) {
  const std::string original = SWH_SHARED_FIXTURES "/c3d/Eb015sr.c3d";
  if (!std::filesystem::exists(original)) GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  const ProgramResult before = swh({"probe", original, "--json"});
  ASSERT_EQ(before.exit_code, 0) << before.err;
  const std::string label = nlohmann::json::parse(before.out)[0]["streams"][0]["names"][0];
  ASSERT_GE(label.size(), 2u);
  // The label's last letter becomes ü as ISO-8859-1 writes it; the file's length is the same.
  const std::string file =
      changed_copy(original, label, label.substr(0, label.size() - 1) + "\xfc", 512, "latin1.c3d");
  const ProgramResult probe = swh({"probe", file, "--json"});
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  const nlohmann::json j = nlohmann::json::parse(probe.out)[0];
  EXPECT_EQ(j["streams"][0]["names"][0], label.substr(0, label.size() - 1) + "ü");
  bool warned = false;
  for (const std::string w : j["warnings"]) warned |= w.find("Windows-1252") != std::string::npos;
  EXPECT_TRUE(warned) << j["warnings"].dump();
  const ProgramResult text = swh({"probe", file});
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("ü"), std::string::npos) << text.out;
  // An error that quotes the label is written as JSON too.
  const ProgramResult gestures = swh({"gestures", file, "--left-hand", "Nobody\xfc", "--json"});
  EXPECT_EQ(gestures.exit_code, 1) << gestures.err;
  const nlohmann::json error = nlohmann::json::parse(gestures.err);
  EXPECT_NE(error["error"]["message"].get<std::string>().find("Nobodyü"), std::string::npos);
}

TEST_F(ForeignText, BvhJointNameInLatin1) {
  const std::string original = "/usr/share/assimp/models/BVH/01_01.bvh";
  if (!std::filesystem::exists(original)) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  const std::string file =
      changed_copy(original, "JOINT LeftUpLeg", "JOINT LeftUpL\xe9g", 0, "latin1.bvh");
  const ProgramResult probe = swh({"probe", file, "--json"});
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  const nlohmann::json j = nlohmann::json::parse(probe.out)[0];
  const nlohmann::json& names = j["streams"][0]["names"];
  EXPECT_NE(std::find(names.begin(), names.end(), "LeftUpLég"), names.end()) << names.dump();
  const ProgramResult gestures = swh({"gestures", file, "--json"});
  ASSERT_EQ(gestures.exit_code, 0) << gestures.err;
  EXPECT_FALSE(nlohmann::json::parse(gestures.out, nullptr, false).is_discarded()) << gestures.out;
  // A joint token that is no keyword, quoted in the error.
  const std::string broken = changed_copy(original, "OFFSET",
                                          "OFF\xa7"
                                          "ET",
                                          0, "broken.bvh");
  const ProgramResult refused = swh({"probe", broken, "--json"});
  EXPECT_EQ(refused.exit_code, 1) << refused.err;
  const nlohmann::json e = nlohmann::json::parse(refused.out)[0];
  EXPECT_NE(e["error"]["message"].get<std::string>().find("OFF§ET"), std::string::npos) << e;
}

TEST_F(ForeignText, BroadcastWavDescriptionInWindows1252) {
  const std::string original = SWH_SHARED_FIXTURES "/bwf/sounddevices_A101_1.WAV";
  if (!std::filesystem::exists(original)) GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  std::string bytes = bytes_of(original);
  const std::size_t bext = bytes.find("bext");
  ASSERT_NE(bext, std::string::npos);
  // The originator (bytes 256–287 of the chunk's data), as Windows-1252 writes "Café €".
  const std::size_t originator = bext + 8 + 256;
  bytes.replace(originator, 6, "Caf\xe9 \x80");
  const std::string file = write("cp1252.wav", bytes);
  const ProgramResult probe = swh({"probe", file, "--json"});
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  const nlohmann::json j = nlohmann::json::parse(probe.out)[0];
  bool described = false, warned = false;
  for (const std::string n : j["notes"])
    described |= n.starts_with("bext v") && n.find(": Café €") != std::string::npos;
  for (const std::string w : j["warnings"])
    warned |=
        w.find("bext Originator at byte " + std::to_string(originator + 3)) != std::string::npos;
  EXPECT_TRUE(described) << j.dump(1);
  EXPECT_TRUE(warned) << j.dump(1);
}

TEST_F(ForeignText, IxmlThatSaysUtf8ButHoldsLatin1) {
  const std::string original = SWH_SHARED_FIXTURES "/bwf/sounddevices_A101_1.WAV";
  if (!std::filesystem::exists(original)) GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  // The recorder's project name "BMH" typed as "BMÉ" on a Latin-1 machine, the chunk still
  // declaring UTF-8.
  const std::string file = changed_copy(original, "<PROJECT>BMH</PROJECT>",
                                        "<PROJECT>BM\xc9</PROJECT>", 0, "latin1-ixml.wav");
  const ProgramResult probe = swh({"probe", file, "--json"});
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  const nlohmann::json j = nlohmann::json::parse(probe.out)[0];
  bool described = false, warned = false;
  for (const std::string n : j["notes"]) described |= n.find("project BMÉ") != std::string::npos;
  for (const std::string w : j["warnings"])
    warned |= w.starts_with("the iXML chunk at byte ") && w.find("line 4") != std::string::npos;
  EXPECT_TRUE(described) << j.dump(1);
  EXPECT_TRUE(warned) << j.dump(1);
  // Its timecode is read as before.
  const ProgramResult clean = swh({"probe", original, "--json"});
  EXPECT_EQ(j["start_timecode"], nlohmann::json::parse(clean.out)[0]["start_timecode"]);
}

// A file name is not text swh may re-encode (the path would name another file): JSON shows its
// bytes that are not UTF-8 as U+FFFD, the terminal as they are, and the file is read all the same.
TEST_F(ForeignText, FileNameInLatin1) {
  const std::string original = SWH_SHARED_FIXTURES "/bwf/sounddevices_A101_1.WAV";
  if (!std::filesystem::exists(original)) GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  const std::string file = write("M\xfcller.wav", bytes_of(original));
  const ProgramResult probe = swh({"probe", file, "--json"});
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  const nlohmann::json j = nlohmann::json::parse(probe.out)[0];
  EXPECT_EQ(j["path"], path("M\xef\xbf\xbdller.wav"));
  EXPECT_EQ(j["streams"][0]["kind"], "audio");
  const ProgramResult text = swh({"probe", file});
  EXPECT_NE(text.out.find(file), std::string::npos) << text.out;
}

TEST_F(ForeignText, GrammarInLatin1IsReadWithAWarning) {
  const std::string grammar = write("latin1.grammar", "Start -> caf\xe9 au lait\n");
  const ProgramResult check = swh({"grammar", "check", grammar, "--json"});
  EXPECT_EQ(check.exit_code, 0) << check.err;
  const nlohmann::json j = nlohmann::json::parse(check.out);
  ASSERT_FALSE(j["diagnostics"].empty());
  EXPECT_EQ(j["diagnostics"][0]["severity"], "warning");
  EXPECT_EQ(j["diagnostics"][0]["line"], 1);
  EXPECT_EQ(j["diagnostics"][0]["column"], 13);
  const ProgramResult script = swh({"grammar", "script", grammar});
  EXPECT_EQ(script.exit_code, 0) << script.err;
  EXPECT_NE(script.out.find("café au lait"), std::string::npos) << script.out;
}

}  // namespace
