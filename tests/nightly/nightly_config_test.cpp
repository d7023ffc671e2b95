// The nightly job's configuration: fields read with their paths from the file's folder, and
// every mistake refused naming the file and what to write (a misspelt threshold is not ignored).
#include "nightly/nightly_config.hpp"

#include <gtest/gtest.h>

#include "core/file.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::nightly {
namespace {

class NightlyConfigFile : public swh::testing::TempFolderTest {
 protected:
  std::string written(const std::string& text) {
    const std::string file = path("nightly.json");
    write_file(file, text);
    return file;
  }
};

TEST_F(NightlyConfigFile, FieldsAndPathsFromItsFolder) {
  const NightlyConfig c = read_nightly_config(written(
      R"({"database": "units.sqlite", "reports": "/var/lib/swh/nightly", "sessions": ["day1"],
          "contexts": "../contexts.jsonl", "strategies": ["dp"], "keep_nights": 7,
          "thresholds": {"joint_error_increase_mm": 1.5, "units_lost": 2}})"));
  EXPECT_EQ(c.database, path("units.sqlite"));
  EXPECT_EQ(c.reports, "/var/lib/swh/nightly");
  EXPECT_EQ(c.contexts, (std::filesystem::path(path("nightly.json")).parent_path().parent_path() /
                         "contexts.jsonl")
                            .lexically_normal()
                            .string());
  EXPECT_EQ(c.sessions, std::vector<std::string>{"day1"});
  EXPECT_EQ(c.strategies, std::vector<std::string>{"dp"});
  EXPECT_EQ(c.keep_nights, 7u);
  EXPECT_DOUBLE_EQ(c.thresholds.joint_error_increase_mm, 1.5);
  EXPECT_EQ(c.thresholds.units_lost, 2u);
  EXPECT_DOUBLE_EQ(c.thresholds.stroke_offset_increase_ms, 30) << "the default stays";
}

TEST_F(NightlyConfigFile, MistakesAreRefusedWithWhatToWrite) {
  struct Case {
    const char* text;
    const char* says;
  };
  for (const Case& c : std::vector<Case>{
           {R"({"database": "u.sqlite", "reports": "r",})", "not valid JSON"},
           {R"([1, 2])", "not a JSON object"},
           {R"({"reports": "r"})", "\"database\""},
           {R"({"database": "u.sqlite"})", "\"reports\""},
           {R"({"database": "u.sqlite", "reports": "r", "sesions": ["a"]})", "\"sesions\""},
           {R"({"database": "u.sqlite", "reports": "r", "thresholds": {"joint_mm": 1}})",
            "\"joint_mm\""},
           {R"({"database": "u.sqlite", "reports": "r", "keep_nights": -1})", "keep_nights"},
           {R"({"database": "u.sqlite", "reports": "r", "keep_nights": 0})", "keep_nights"},
           {R"({"database": 3, "reports": "r"})", "\"database\" is a text"},
           {R"({"database": "u", "reports": "r", "thresholds": {"units_lost": 1.5}})",
            "units_lost"},
           {R"({"database": "u", "reports": "r", "contexts": "c.jsonl", "strategies": []})",
            "strategy"}}) {
    try {
      read_nightly_config(written(c.text));
      ADD_FAILURE() << c.text << " was read";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos)
          << c.text << ": " << e.what();
      EXPECT_EQ(e.where().source, path("nightly.json"));
      EXPECT_FALSE(e.hint().empty());
    }
  }
  try {
    read_nightly_config(written("{\n  \"database\": \"u\",\n  \"reports\" \"r\"\n}"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 3) << e.what();
  }
  EXPECT_THROW(read_nightly_config(path("missing.json")), Error);
}

}  // namespace
}  // namespace swh::nightly
