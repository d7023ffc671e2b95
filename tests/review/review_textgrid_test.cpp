// A take out to Praat and back: export, scripted edits as an analyst makes them in Praat, import
// as changes, the state that results; a change made on an old export kept as a conflict; UTF-16
// files; files of another take or edited beyond recognition refused.
#include "review/review_textgrid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "align/aligner.hpp"
#include "align/session_alignment.hpp"
#include "formats/textgrid.hpp"
#include "ingest/take_ingest.hpp"
#include "review/session_proposals.hpp"
#include "store/session.hpp"
#include "support/proposed_session.hpp"
#include "support/simulated_session.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::review {
namespace {

class ReviewTextGrid : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    swh::testing::TempFolderTest::SetUp();
    if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
    store_.emplace(
        swh::testing::proposed_tutor_store(path("store"), {"S01_L001_T01", "S01_L002_T01"}));
  }
  store::TakeRecord take(const std::string& name) {
    return store::require_take(store_->catalog(), store::require_session(*store_, "day1"), name);
  }
  std::vector<store::AnnotationState> items(const store::TakeRecord& t) {
    return store_->catalog().annotations().of_take(t.id);
  }
  std::optional<store::Store> store_;
};

formats::TextGridTier& tier(formats::TextGrid& grid, const char* name) {
  for (formats::TextGridTier& t : grid.tiers)
    if (t.name == name) return t;
  throw std::runtime_error(std::string("no tier ") + name);
}

std::string replace_first_word(const std::string& label, const std::string& word) {
  return word + label.substr(label.find(' '));
}

std::map<std::string, int> count_actions(const std::vector<PlannedChange>& plan) {
  std::map<std::string, int> out;
  for (const PlannedChange& c : plan) ++out[std::string(store::kAnnotationActionNames[c.action])];
  return out;
}

std::string utf16le(const std::string& ascii) {
  std::string out = "\xFF\xFE";
  for (char c : ascii) {
    out += c;
    out += '\0';
  }
  return out;
}

TEST_F(ReviewTextGrid, EditsInPraatBecomeChanges) {
  const store::TakeRecord t = take("L001_T01");
  const TakeAnalysis analysis = analyse_take(*store_, t);
  const std::string exported = review_textgrid(analysis, items(t), "day1");
  // Untouched, the file changes nothing.
  EXPECT_TRUE(
      textgrid_changes(store_->catalog(), analysis, "day1", exported, "a.TextGrid").empty());

  formats::TextGrid grid = formats::parse_textgrid(exported, "a.TextGrid");
  ASSERT_EQ(grid.tiers.size(), 7u);
  EXPECT_EQ(tier(grid, kTierWords).intervals.size() >= analysis.words.size(), true);
  std::vector<formats::TextGridPoint>& accents = tier(grid, kTierAccents).points;
  ASSERT_GE(accents.size(), 4u);
  // The analyst confirms one accent, moves a second by 30 ms, deletes a third, adds one.
  accents[0].mark = replace_first_word(accents[0].mark, "ok");
  accents[1].time_s += 0.03;
  const double deleted_at = accents[2].time_s;
  accents.erase(accents.begin() + 2);
  accents.push_back({analysis.phrases.back().end_s - 0.1, "an accent swh missed"});
  std::sort(accents.begin(), accents.end(),
            [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
  // Rejects the first stroke, classifies two phrases.
  std::vector<formats::TextGridPoint>& strokes = tier(grid, kTierStrokes).points;
  ASSERT_FALSE(strokes.empty());
  strokes[0].mark = replace_first_word(strokes[0].mark, "x");
  std::vector<formats::TextGridInterval>& classes = tier(grid, kTierGestureClass).intervals;
  int classified = 0;
  for (formats::TextGridInterval& i : classes) {
    // Each phrase's own interval; the gaps between them are empty intervals.
    const bool a_phrase =
        std::any_of(analysis.phrases.begin(), analysis.phrases.end(),
                    [&](const auto& p) { return std::abs(p.start_s - i.start_s) < 1e-6; });
    if (!a_phrase) continue;
    i.text = classified++ == 0 ? "d" : "expressive";
    if (classified == 2) break;
  }
  const std::string edited = formats::textgrid_text(grid);

  const std::vector<PlannedChange> plan =
      textgrid_changes(store_->catalog(), analysis, "day1", edited, "a.TextGrid");
  const std::map<std::string, int> actions = count_actions(plan);
  EXPECT_EQ(actions,
            (std::map<std::string, int>{
                {"added", 1}, {"classified", 2}, {"confirmed", 1}, {"moved", 1}, {"rejected", 2}}));
  for (const PlannedChange& c : plan) EXPECT_FALSE(describe(c).empty());
  // Praat saves a file with a non-ASCII label as UTF-16: the same changes.
  EXPECT_EQ(
      textgrid_changes(store_->catalog(), analysis, "day1", utf16le(edited), "a.TextGrid").size(),
      plan.size());

  const AppliedChanges done =
      apply_changes(store_->catalog(), t, plan, "ana", "textgrid a.TextGrid");
  EXPECT_EQ(done.changes, plan.size());
  EXPECT_EQ(done.conflicts, 0u);
  std::map<std::string, int> states;
  bool deleted_rejected = false;
  for (const store::AnnotationState& s : items(t)) {
    ++states[std::string(store::kAnnotationKindNames[s.item.kind]) + " " +
             std::string(store::state_name(s.state))];
    if (s.item.kind == store::AnnotationKind::pitch_accent &&
        s.state == store::AnnotationAction::rejected && std::abs(s.time_s - deleted_at) < 1e-6)
      deleted_rejected = true;
    if (s.state.has_value()) {
      EXPECT_EQ(s.analyst, "ana");
    }
  }
  EXPECT_EQ(states["pitch_accent confirmed"], 1);
  EXPECT_EQ(states["pitch_accent moved"], 1);
  EXPECT_EQ(states["pitch_accent added"], 1);
  EXPECT_EQ(states["stroke rejected"], 1);
  EXPECT_EQ(states["gesture_class classified"], 2);
  EXPECT_TRUE(deleted_rejected) << "a deleted point is a rejection";
  // Exported again, the file shows the new state and changes nothing.
  const std::string again = review_textgrid(analysis, items(t), "day1");
  EXPECT_NE(again.find("expressive #i"), std::string::npos);
  EXPECT_TRUE(textgrid_changes(store_->catalog(), analysis, "day1", again, "b.TextGrid").empty());

  // A second analyst edits the first export, unaware: the change is kept as a conflict.
  formats::TextGrid stale = formats::parse_textgrid(exported, "old.TextGrid");
  tier(stale, kTierAccents).points[0].time_s += 0.05;  // the point ana confirmed
  const std::vector<PlannedChange> late = textgrid_changes(
      store_->catalog(), analysis, "day1", formats::textgrid_text(stale), "old.TextGrid");
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(apply_changes(store_->catalog(), t, late, "ben", "textgrid old.TextGrid").conflicts,
            1u);
  std::size_t conflicts = 0;
  for (const store::AnnotationState& s : items(t)) conflicts += s.conflict;
  EXPECT_EQ(conflicts, 1u);
}

TEST_F(ReviewTextGrid, SavingAndImportingAgainStoresOnlyWhatChanged) {
  const store::TakeRecord t = take("L002_T01");
  const TakeAnalysis analysis = analyse_take(*store_, t);
  formats::TextGrid grid =
      formats::parse_textgrid(review_textgrid(analysis, items(t), "day1"), "b.TextGrid");
  std::vector<formats::TextGridPoint>& accents = tier(grid, kTierAccents).points;
  ASSERT_GE(accents.size(), 3u);
  // One accent moved and confirmed, one rejected, one added.
  accents[0].time_s += 0.02;
  accents[0].mark = replace_first_word(accents[0].mark, "ok");
  accents[1].mark = replace_first_word(accents[1].mark, "x");
  accents.push_back({analysis.phrases.back().end_s - 0.05, "confirmed missed"});
  const std::string first_save = formats::textgrid_text(grid);
  const std::string file = path("b.TextGrid");
  auto import = [&](const std::string& bytes) {
    const std::vector<PlannedChange> plan =
        textgrid_changes(store_->catalog(), analysis, "day1", bytes, file);
    const AppliedChanges done =
        apply_changes(store_->catalog(), t, plan, "ana", import_source("textgrid", file));
    EXPECT_EQ(done.conflicts, 0u);
    return plan.size();
  };
  EXPECT_EQ(import(first_save), 3u);
  const std::vector<store::AnnotationState> after_first = items(t);
  // The same file again: nothing to store, no conflict, no new version.
  EXPECT_EQ(import(first_save), 0u);
  EXPECT_EQ(items(t).size(), after_first.size());
  for (std::size_t i = 0; i < after_first.size(); ++i)
    EXPECT_EQ(items(t)[i].version, after_first[i].version);
  // A later save of it, the moved accent moved once more and another rejected: those two only.
  accents[0].time_s += 0.02;
  accents[2].mark = replace_first_word(accents[2].mark, "x");
  EXPECT_EQ(import(formats::textgrid_text(grid)), 2u);
  std::size_t conflicts = 0;
  for (const store::AnnotationState& s : items(t)) conflicts += s.conflict;
  EXPECT_EQ(conflicts, 0u);
}

TEST_F(ReviewTextGrid, FilesOfAnotherTakeOrBeyondRecognitionAreRefused) {
  const store::TakeRecord one = take("L001_T01"), two = take("L002_T01");
  const TakeAnalysis first = analyse_take(*store_, one), second = analyse_take(*store_, two);
  const std::string of_two = review_textgrid(second, items(two), "day1");
  try {
    textgrid_changes(store_->catalog(), first, "day1", of_two, "two.TextGrid");
    FAIL() << "a file of L002_T01 imported into L001_T01";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::conflict);
    EXPECT_NE(std::string(e.what()).find("of take L002_T01"), std::string::npos) << e.what();
  }
  formats::TextGrid grid =
      formats::parse_textgrid(review_textgrid(first, items(one), "day1"), "a.TextGrid");
  for (formats::TextGridInterval& i : tier(grid, kTierWords).intervals)
    if (!i.text.empty()) {
      i.text = "banana";
      break;
    }
  try {
    textgrid_changes(store_->catalog(), first, "day1", formats::textgrid_text(grid), "a.TextGrid");
    FAIL() << "a file whose words were rewritten";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::conflict);
    EXPECT_NE(std::string(e.what()).find("\"banana\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(textgrid_changes(store_->catalog(), first, "day1", "not a TextGrid", "x.TextGrid"),
               Error);
  const std::string plain =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = 1\ntiers? "
      "<absent>\n";
  EXPECT_THROW(textgrid_changes(store_->catalog(), first, "day1", plain, "y.TextGrid"), Error);
}

TEST(ReviewWords, StatesAndClassesAsAnalystsTypeThem) {
  EXPECT_EQ(state_of_word("OK"), "confirmed");
  EXPECT_EQ(state_of_word("x"), "rejected");
  EXPECT_EQ(state_of_word("proposed"), "proposed");
  EXPECT_EQ(state_of_word("maybe"), "");
  EXPECT_EQ(gesture_class_of("D"), GestureClass::descriptive);
  EXPECT_EQ(gesture_class_of("expressive #i3.1"), GestureClass::expressive);
  EXPECT_FALSE(gesture_class_of("beat"));
  ItemKey key;
  EXPECT_TRUE(parse_item_key("proposed 0.74 long #p12.3", key));
  EXPECT_TRUE(key.proposal);
  EXPECT_EQ(key.id, 12);
  EXPECT_EQ(key.version, 3);
  EXPECT_FALSE(parse_item_key("proposed #p12", key));
  EXPECT_FALSE(parse_item_key("#p12.3 trailing", key));
}

}  // namespace
}  // namespace swh::review
