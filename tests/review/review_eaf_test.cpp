// ELAN documents: the shared EAF 3.0 files read as ELAN wrote them; a take out to ELAN with its
// media, effort file, vocabularies and tiers in the schema's order, and edits back in as
// analysts' changes; damaged documents refused with the line.
#include "review/review_eaf.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>

#include "align/aligner.hpp"
#include "align/session_alignment.hpp"
#include "core/file.hpp"
#include "ingest/take_ingest.hpp"
#include "review/session_proposals.hpp"
#include "store/session.hpp"
#include "support/proposed_session.hpp"
#include "support/run_program.hpp"
#include "support/simulated_session.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::review {
namespace {

namespace fs = std::filesystem;

TEST(Eaf, ReadsTheSharedDocuments) {
  const std::string dir = SWH_SHARED_FIXTURES "/eaf";
  if (!fs::exists(dir)) GTEST_SKIP() << dir << " is absent: skipped";
  const formats::EafDocument sample =
      formats::parse_eaf(read_file(dir + "/sample_3.0.eaf"), "sample_3.0.eaf");
  EXPECT_EQ(sample.tiers.size(), 6u);
  EXPECT_EQ(sample.media.size(), 1u);
  EXPECT_EQ(sample.media[0].mime_type, "audio/x-wav");
  EXPECT_EQ(sample.linked_files.size(), 2u);
  EXPECT_EQ(sample.vocabularies.size(), 5u);
  EXPECT_EQ(sample.linguistic_types.size(), 6u);
  std::size_t alignable = 0, referring = 0;
  for (const formats::EafTier& t : sample.tiers) {
    for (const formats::EafAnnotation& a : t.annotations) {
      alignable += !a.ref.empty() ? 0 : 1;
      referring += a.ref.empty() ? 0 : 1;
      if (a.start_ms && a.end_ms) {
        EXPECT_LE(*a.start_ms, *a.end_ms) << t.id << " " << a.id;
      }
    }
  }
  EXPECT_EQ(alignable, 4788u);
  EXPECT_EQ(referring, 3990u);
  EXPECT_EQ(sample.property("lastUsedAnnotationId"), "8778");

  const formats::EafDocument video =
      formats::parse_eaf(read_file(dir + "/videoplayback_2.mp4.eaf"), "v.eaf");
  ASSERT_EQ(video.tiers.size(), 1u);
  EXPECT_EQ(video.tiers[0].id, "PREDICTED");
  ASSERT_EQ(video.tiers[0].annotations.size(), 5u);
  EXPECT_EQ(video.tiers[0].annotations[0].value, "Gesture");
  EXPECT_EQ(*video.tiers[0].annotations[0].end_ms, 3862);
  EXPECT_EQ(video.media[0].mime_type, "video/mp4");
}

TEST(Eaf, DamagedDocumentsAreRefusedWithTheLine) {
  try {
    formats::parse_eaf(
        "<?xml version=\"1.0\"?>\n<ANNOTATION_DOCUMENT>\n<HEADER>\n</ANNOTATION_DOCUMENT>",
        "bad.eaf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::parse_error);
    EXPECT_NE(std::string(e.what()).find("bad.eaf"), std::string::npos) << e.what();
  }
  EXPECT_THROW(formats::parse_eaf("<TextGrid/>", "x.eaf"), Error) << "not an ANNOTATION_DOCUMENT";
  const std::string missing_slot =
      "<ANNOTATION_DOCUMENT><TIME_ORDER/><TIER TIER_ID=\"t\"><ANNOTATION><ALIGNABLE_ANNOTATION "
      "ANNOTATION_ID=\"a1\" TIME_SLOT_REF1=\"ts1\" TIME_SLOT_REF2=\"ts2\"><ANNOTATION_VALUE>x"
      "</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION></TIER></ANNOTATION_DOCUMENT>";
  try {
    formats::parse_eaf(missing_slot, "slots.eaf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("time slot \"ts1\""), std::string::npos) << e.what();
  }
  // An entity defined to read a file is not expanded.
  const std::string entity =
      "<?xml version=\"1.0\"?><!DOCTYPE d [<!ENTITY x SYSTEM \"file:///etc/passwd\">]>"
      "<ANNOTATION_DOCUMENT AUTHOR=\"&x;\"/>";
  try {
    EXPECT_EQ(formats::parse_eaf(entity, "xxe.eaf").author.find("root:"), std::string::npos);
  } catch (const Error&) {
  }
}

class ReviewEaf : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    swh::testing::TempFolderTest::SetUp();
    if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
    store_.emplace(swh::testing::proposed_tutor_store(path("store"), {"S01_L001_T01"}));
    take_ =
        store::require_take(store_->catalog(), store::require_session(*store_, "day1"), "L001_T01");
  }
  std::optional<store::Store> store_;
  store::TakeRecord take_;
};

TEST_F(ReviewEaf, OutToElanAndBack) {
  store::Catalog& catalog = store_->catalog();
  const TakeAnalysis analysis = analyse_take(*store_, take_);
  const EafExport out =
      review_eaf(analysis, catalog.annotations().of_take(take_.id), "day1",
                 {{"file:///review/L001_T01.wav", "audio/x-wav", "./L001_T01.wav", {}},
                  {"file:///store/cam.mov", "video/quicktime", "", -212}},
                 path("L001_T01_effort.csv"));
  write_file(path("L001_T01.eaf"), out.eaf);
  // Well-formed, with the top-level elements in EAF 3.0's order.
  if (fs::exists("/usr/bin/xmllint")) {
    swh::testing::ProgramResult lint =
        swh::testing::run_program({"/usr/bin/xmllint", "--noout", path("L001_T01.eaf")});
    EXPECT_EQ(lint.exit_code, 0) << lint.err;
  }
  std::vector<std::string> order;
  const std::regex top("\n    <([A-Z_]+)");
  for (std::sregex_iterator m(out.eaf.begin(), out.eaf.end(), top), end; m != end; ++m) {
    if (order.empty() || order.back() != (*m)[1]) order.push_back((*m)[1]);
  }
  EXPECT_EQ(order, (std::vector<std::string>{"HEADER", "TIME_ORDER", "TIER", "LINGUISTIC_TYPE",
                                             "LANGUAGE", "CONSTRAINT", "CONTROLLED_VOCABULARY"}));

  const formats::EafDocument d = formats::parse_eaf(out.eaf, "L001_T01.eaf");
  ASSERT_EQ(d.media.size(), 2u);
  EXPECT_EQ(d.media[1].time_origin_ms, -212);
  ASSERT_EQ(d.linked_files.size(), 1u);
  EXPECT_EQ(d.linked_files[0].relative_url, "./L001_T01_effort.csv");
  EXPECT_NE(out.effort_csv.find("time_s,"), std::string::npos);
  EXPECT_GT(std::count(out.effort_csv.begin(), out.effort_csv.end(), '\n'), 500);
  for (const char* id : {kTierSwh, kTierPhrases, kTierWords, kTierPhones, kTierAccents,
                         kTierStrokes, kTierGestureClass, kTierPhasesLeft, kTierPhasesRight}) {
    EXPECT_TRUE(d.tier(id)) << id;
  }
  ASSERT_EQ(d.vocabularies.size(), 2u);
  EXPECT_EQ(d.vocabularies[1].entries.size(), 4u) << "preparation, stroke, hold, retraction";
  std::size_t phases =
      d.tier(kTierPhasesLeft)->annotations.size() + d.tier(kTierPhasesRight)->annotations.size();
  EXPECT_GE(phases, 6u);
  // Untouched, it changes nothing.
  EXPECT_TRUE(eaf_changes(catalog, analysis, "day1", out.eaf, "L001_T01.eaf").empty());

  // In ELAN: an accent dragged 40 ms later, another marked ok, a phrase classified from the
  // vocabulary, a stroke annotation deleted.
  formats::EafDocument edited = d;
  auto tier = [&](const char* id) -> formats::EafTier& {
    return *std::find_if(edited.tiers.begin(), edited.tiers.end(),
                         [&](const formats::EafTier& t) { return t.id == id; });
  };
  std::vector<formats::EafAnnotation>& accents = tier(kTierAccents).annotations;
  ASSERT_GE(accents.size(), 2u);
  *accents[0].start_ms += 40;
  *accents[0].end_ms += 40;
  accents[1].value = "ok" + accents[1].value.substr(accents[1].value.find(' '));
  tier(kTierGestureClass).annotations[0].value = "expressive";
  tier(kTierGestureClass).annotations[0].cve_ref = "class_expressive";
  tier(kTierStrokes).annotations.erase(tier(kTierStrokes).annotations.begin());
  const std::vector<PlannedChange> plan =
      eaf_changes(catalog, analysis, "day1", formats::eaf_text(edited), "edited.eaf");
  std::map<std::string, int> actions;
  for (const PlannedChange& c : plan)
    ++actions[std::string(store::kAnnotationActionNames[c.action])];
  EXPECT_EQ(actions, (std::map<std::string, int>{
                         {"classified", 1}, {"confirmed", 1}, {"moved", 1}, {"rejected", 1}}));
  EXPECT_EQ(apply_changes(catalog, take_, plan, "ana", "eaf edited.eaf").changes, 4u);
  std::size_t decided = 0;
  for (const store::AnnotationState& s : catalog.annotations().of_take(take_.id))
    decided += s.state.has_value();
  EXPECT_EQ(decided, 4u);

  // A document of another session's take is refused.
  std::string other = out.eaf;
  other.replace(other.find("session day1"), 12, "session day2");
  EXPECT_THROW(eaf_changes(catalog, analysis, "day1", other, "other.eaf"), Error);
}

// Gesture phases and notes come back from ELAN too: a phase resized, one deleted, one drawn
// for the other hand, a note written; importing the same document again changes nothing, and
// a note's text edited later is one change.
TEST_F(ReviewEaf, PhaseEditsAndNotesComeBack) {
  store::Catalog& catalog = store_->catalog();
  const TakeAnalysis analysis = analyse_take(*store_, take_);
  auto export_now = [&] {
    return formats::parse_eaf(review_eaf(analysis, catalog.annotations().of_take(take_.id), "day1",
                                         {}, path("effort.csv"))
                                  .eaf,
                              "L001_T01.eaf");
  };
  formats::EafDocument d = export_now();
  auto tier = [&](formats::EafDocument& doc, const char* id) -> formats::EafTier& {
    return *std::find_if(doc.tiers.begin(), doc.tiers.end(),
                         [&](const formats::EafTier& t) { return t.id == id; });
  };
  ASSERT_TRUE(d.tier(kTierNotes));
  std::vector<formats::EafAnnotation>& left = tier(d, kTierPhasesLeft).annotations;
  std::vector<formats::EafAnnotation>& right = tier(d, kTierPhasesRight).annotations;
  std::vector<formats::EafAnnotation>& phases = left.size() >= 2 ? left : right;
  ASSERT_GE(phases.size(), 2u);
  *phases[0].end_ms += 60;
  phases.erase(phases.begin() + 1);
  const std::int64_t end_ms = static_cast<std::int64_t>(analysis.duration_s() * 1000);
  (&phases == &left ? right : left)
      .push_back({"a900", end_ms - 300, end_ms - 100, "hold", "phase_hold", ""});
  tier(d, kTierNotes).annotations.push_back({"a901", 200, 900, "breath before the line", "", ""});
  const std::string edited = formats::eaf_text(d);
  const std::vector<PlannedChange> plan =
      eaf_changes(catalog, analysis, "day1", edited, path("L001_T01.eaf"));
  std::map<std::string, int> actions;
  for (const PlannedChange& c : plan)
    ++actions[std::string(store::kAnnotationActionNames[c.action])];
  EXPECT_EQ(actions, (std::map<std::string, int>{
                         {"added", 1}, {"moved", 1}, {"noted", 1}, {"rejected", 1}}));
  const std::string source = import_source("eaf", path("L001_T01.eaf"));
  EXPECT_EQ(apply_changes(catalog, take_, plan, "ana", source).conflicts, 0u);
  EXPECT_TRUE(eaf_changes(catalog, analysis, "day1", edited, path("L001_T01.eaf")).empty())
      << "the same document again";

  formats::EafDocument again = export_now();
  ASSERT_EQ(tier(again, kTierNotes).annotations.size(), 1u);
  EXPECT_EQ(tier(again, kTierNotes).annotations[0].value, "breath before the line");
  tier(again, kTierNotes).annotations[0].value = "breath, then the line";
  const std::vector<PlannedChange> note =
      eaf_changes(catalog, analysis, "day1", formats::eaf_text(again), path("L001_T01.again.eaf"));
  ASSERT_EQ(note.size(), 1u);
  EXPECT_EQ(note[0].action, store::AnnotationAction::noted);
  EXPECT_EQ(note[0].label, "breath, then the line");

  // The note retyped on a Latin-1 machine by an editor that kept the UTF-8 declaration: read
  // with the characters typed, and warned of.
  tier(again, kTierNotes).annotations[0].value = "M\xc3\xbcller breathes";
  std::string latin1 = formats::eaf_text(again);
  latin1.replace(latin1.find("M\xc3\xbcller"), 7, "M\xfcller");
  std::vector<std::string> warnings;
  const std::vector<PlannedChange> typed =
      eaf_changes(catalog, analysis, "day1", latin1, path("L001_T01.latin1.eaf"), &warnings);
  ASSERT_EQ(typed.size(), 1u);
  EXPECT_EQ(typed[0].label, "Müller breathes");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("not the UTF-8 it says"), std::string::npos) << warnings[0];
}

}  // namespace
}  // namespace swh::review
