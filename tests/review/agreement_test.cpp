// Two analysts on one session, their decisions stored as `swh review` stores them
// (apply_changes): accents placed within the tolerance agree and beyond it do not, a stroke
// one rejects and the other confirms is a disagreement, gesture classes give Cohen's kappa, and
// every disagreement is listed with what each placed.
#include "review/agreement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "align/aligner.hpp"
#include "align/session_alignment.hpp"
#include "ingest/take_ingest.hpp"
#include "review/review_changes.hpp"
#include "review/session_proposals.hpp"
#include "store/session.hpp"
#include "support/proposed_session.hpp"
#include "support/simulated_session.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::review {
namespace {

using store::AnnotationAction;
using store::AnnotationKind;

class ReviewAgreement : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    swh::testing::TempFolderTest::SetUp();
    if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
    store_.emplace(
        swh::testing::proposed_tutor_store(path("store"), {"S01_L001_T01", "S01_L002_T01"}));
  }
  std::vector<store::TakeRecord> takes() {
    return store_->catalog().takes().latest_versions(store::require_session(*store_, "day1").id);
  }
  std::optional<store::Store> store_;
};

PlannedChange decision(const store::AnnotationState& s, AnnotationAction action, double time_s) {
  PlannedChange c = change_of(s, action);
  c.time_s = time_s;
  c.end_s = s.end_s > s.time_s ? s.end_s : time_s;  // a span keeps its end, a point moves
  return c;
}

PlannedChange classification(int phrase, const std::string& label) {
  PlannedChange c;
  c.kind = AnnotationKind::gesture_class;
  c.phrase = phrase;
  c.action = AnnotationAction::classified;
  c.label = label;
  return c;
}

TEST_F(ReviewAgreement, PhrasesWithinTheToleranceAgreeAndTheRestAreListed) {
  store::Catalog& catalog = store_->catalog();
  const std::vector<store::TakeRecord> all = takes();
  ASSERT_EQ(all.size(), 2u);
  std::size_t accent_phrases = 0, stroke_phrases = 0, phrases = 0;
  std::map<std::string, std::size_t> ana_classes, ben_classes;
  for (std::size_t t = 0; t < all.size(); ++t) {
    const store::TakeRecord& take = all[t];
    std::vector<PlannedChange> ana, ben;
    std::set<int> with_accent, with_stroke;
    bool first_stroke = true, first_accent = true;
    for (const store::AnnotationState& s : catalog.annotations().of_take(take.id)) {
      if (s.item.kind == AnnotationKind::pitch_accent) {
        with_accent.insert(s.item.phrase);
        ana.push_back(decision(s, AnnotationAction::confirmed, s.time_s));
        // Ben hears every accent 30 ms later (within 50 ms), but the second take's first 80 ms.
        const double late = t == 1 && first_accent ? 0.080 : 0.030;
        first_accent = false;
        ben.push_back(decision(s, AnnotationAction::moved, s.time_s + late));
      } else if (s.item.kind == AnnotationKind::stroke) {
        with_stroke.insert(s.item.phrase);
        // Ana rejects the first take's first stroke, which Ben confirms.
        ana.push_back(decision(
            s, t == 0 && first_stroke ? AnnotationAction::rejected : AnnotationAction::confirmed,
            s.time_s));
        first_stroke = false;
        ben.push_back(decision(s, AnnotationAction::confirmed, s.time_s));
      }
    }
    const std::size_t take_phrases =
        catalog.alignments().phrases(catalog.alignments().latest(take.id)->id).size();
    for (int p = 0; p < static_cast<int>(take_phrases); ++p) {
      const std::string a = p % 2 ? "expressive" : "descriptive";
      // Ben classes the first take's first phrase the other way.
      const std::string b = t == 0 && p == 0 ? "expressive" : a;
      ana.push_back(classification(p, a));
      ben.push_back(classification(p, b));
      ++ana_classes[a];
      ++ben_classes[b];
    }
    apply_changes(catalog, take, ana, "ana", "test");
    // Ben decides after Ana, on the versions she left.
    std::vector<PlannedChange> rebased;
    const std::vector<store::AnnotationState> now = catalog.annotations().of_take(take.id);
    for (PlannedChange c : ben) {
      for (const store::AnnotationState& s : now)
        if (s.item.proposal_id == c.proposal_id && s.item.kind == c.kind &&
            s.item.phrase == c.phrase &&
            (c.proposal_id != 0 || c.kind == AnnotationKind::gesture_class)) {
          c.item_id = s.item.id;
          c.base_version = s.version;
        }
      rebased.push_back(c);
    }
    apply_changes(catalog, take, rebased, "ben", "test");
    accent_phrases += with_accent.size();
    stroke_phrases += with_stroke.size();
    phrases += take_phrases;
  }
  ASSERT_GT(accent_phrases, 2u);
  ASSERT_GT(stroke_phrases, 1u);

  const Agreement a = review_agreement(*store_, "day1", "ana", "ben");
  EXPECT_EQ(a.accents.phrases, accent_phrases);
  EXPECT_EQ(a.accents.agreed, accent_phrases - 1);
  EXPECT_EQ(a.strokes.phrases, stroke_phrases);
  EXPECT_EQ(a.strokes.agreed, stroke_phrases - 1);
  EXPECT_EQ(a.classes.phrases, phrases);
  EXPECT_EQ(a.classes.agreed, phrases - 1);
  const double n = static_cast<double>(phrases);
  double chance = 0;
  for (const auto& [label, count] : ana_classes)
    chance += static_cast<double>(count) / n * static_cast<double>(ben_classes[label]) / n;
  EXPECT_NEAR(a.classes.kappa, ((n - 1) / n - chance) / (1 - chance), 1e-12);
  EXPECT_LT(a.classes.kappa, 1);

  ASSERT_EQ(a.disagreements.size(), 3u);
  std::map<std::string, const Disagreement*> by_tier;
  for (const Disagreement& d : a.disagreements) by_tier[d.tier] = &d;
  ASSERT_EQ(by_tier.size(), 3u);
  EXPECT_EQ(by_tier["pitch accents"]->take, all[1].name);
  EXPECT_EQ(by_tier["strokes"]->take, all[0].name);
  EXPECT_EQ(by_tier["strokes"]->first.size() + 1, by_tier["strokes"]->second.size())
      << "Ana placed one stroke fewer";
  EXPECT_EQ(by_tier["gesture class"]->first, std::vector<std::string>{"descriptive"});
  EXPECT_EQ(by_tier["gesture class"]->second, std::vector<std::string>{"expressive"});

  // A wider tolerance takes in Ben's 80 ms; the same analyst twice is refused.
  EXPECT_EQ(review_agreement(*store_, "day1", "ana", "ben", 0.1).accents.agreed, accent_phrases);
  EXPECT_THROW(review_agreement(*store_, "day1", "ana", "ana"), Error);
  EXPECT_EQ(review_agreement(*store_, "day1", "ana", "cleo").accents.phrases, 0u);
}

}  // namespace
}  // namespace swh::review
