// Hand effort: points found by the names real systems give them, a motion of known speed with
// an occluded stretch, real motion capture (dart-doc's freeform C3D, the A.R.T. hands file),
// and the simulator's gestures, whose strokes it knows.
#include "prosody/effort.hpp"
#include "prosody/gestures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <nlohmann/json.hpp>

#include "core/file.hpp"
#include "formats/point_tracks.hpp"
#include "motion/forward_kinematics.hpp"
#include "support/simulated_session.hpp"
#include "swh/error.hpp"

namespace swh::prosody {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> labels_at(const std::vector<std::string>& labels,
                                   const std::vector<std::size_t>& points) {
  std::vector<std::string> out;
  for (std::size_t p : points) out.push_back(labels[p]);
  return out;
}

TEST(Effort, HandPointsByTheirNames) {
  const std::vector<std::string> vicon = {"Nick01:LFHD",   "Nick01:LOWR",   "Nick01:LIWR",
                                          "Nick01:LWRE",   "Nick01:LIHAND", "Nick01:LSHN",
                                          "Nick01:ROHAND", "Nick01:LELB",   "Nick01:LFIN"};
  EXPECT_EQ(labels_at(vicon, hand_points(vicon, Side::left)),
            (std::vector<std::string>{"Nick01:LOWR", "Nick01:LIWR", "Nick01:LWRE", "Nick01:LIHAND",
                                      "Nick01:LFIN"}));
  EXPECT_EQ(labels_at(vicon, hand_points(vicon, Side::right)),
            (std::vector<std::string>{"Nick01:ROHAND"}));
  const std::vector<std::string> art = {"Human4:LSHO", "Human4:LHAN", "Human4:RHAN", "Human4:RLAR"};
  EXPECT_EQ(labels_at(art, hand_points(art, Side::right)),
            (std::vector<std::string>{"Human4:RHAN"}));
  const std::vector<std::string> bvh = {"LowerBack",  "LeftHand", "LeftForeArm",
                                        "RightWrist", "l_wrist",  "Head"};
  EXPECT_EQ(labels_at(bvh, hand_points(bvh, Side::left)),
            (std::vector<std::string>{"LeftHand", "l_wrist"}));
  EXPECT_EQ(labels_at(bvh, hand_points(bvh, Side::right)),
            (std::vector<std::string>{"RightWrist"}));
}

// Two markers 5 cm apart on a hand swinging 20 cm to each side once a second, at 120 Hz.
PointTracks swinging_hand(std::size_t frames) {
  PointTracks t;
  t.source = "swing";
  t.rate_hz = 120;
  t.frames = frames;
  t.labels = {"LWRA", "LFIN"};
  for (std::size_t f = 0; f < frames; ++f) {
    const double x = 0.2 * std::sin(2 * std::numbers::pi * static_cast<double>(f) / 120);
    t.positions.push_back({x, 1.0, 1.2});
    t.positions.push_back({x + 0.05, 1.0, 1.2});
    t.seen.push_back(true);
    t.seen.push_back(true);
  }
  return t;
}

TEST(Effort, KnownMotionWithAnOccludedStretch) {
  PointTracks t = swinging_hand(480);
  for (std::size_t f = 200; f < 210; ++f) t.seen[t.index(f, 1)] = false;  // 83 ms unseen
  const Effort e = motion_effort(t);
  ASSERT_EQ(e.hands.size(), 1u) << "no right hand in the take";
  EXPECT_EQ(e.notes, (std::vector<std::string>{"no right hand point found"}));
  ASSERT_EQ(e.gaps.size(), 1u);
  EXPECT_EQ(e.gaps[0].label, "LFIN");
  EXPECT_EQ(e.gaps[0].first_frame, 200u);
  EXPECT_EQ(e.gaps[0].frames, 10u);
  const HandEffort& hand = e.hands[0];
  EXPECT_TRUE(hand.interpolated[205]);
  EXPECT_FALSE(hand.interpolated[100]);
  for (std::size_t f = 60; f < 420; ++f) {
    const double want = 0.2 * 2 * std::numbers::pi *
                        std::abs(std::cos(2 * std::numbers::pi * static_cast<double>(f) / 120));
    // A straight line across the gap bends the centre's path a little, and the filter spreads
    // it over a few frames.
    const bool near_gap = f >= 190 && f < 220;
    EXPECT_NEAR(hand.speed[f], want, near_gap ? 0.06 : 0.01) << f;
    EXPECT_NEAR(hand.energy[f], 0.5 * 0.006 * hand.speed[f] * hand.speed[f], 1e-12);
  }
  // Fastest through the middle of the swing, at rest at its ends.
  EXPECT_GT(hand.speed[120], 1.2);
  EXPECT_LT(hand.speed[150], 0.05);
  EXPECT_GT(hand.acceleration[150], 7.0);  // 0.2 m × (2π/s)² = 7.9 m/s²
}

TEST(Effort, RefusesWhatItCannotMeasure) {
  PointTracks t = swinging_hand(100);
  EffortOptions named;
  named.right_hand = {"RWRA"};
  EXPECT_THROW(motion_effort(t, named), Error);
  t.labels = {"HEAD", "C7"};
  try {
    motion_effort(t);
    ADD_FAILURE() << "found hands in a head";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::not_found);
  }
  t.rate_hz = 0;
  EXPECT_THROW(motion_effort(t), Error);
}

void expect_plausible(const Effort& e, const std::string& file) {
  ASSERT_EQ(e.hands.size(), 2u) << file;
  for (const HandEffort& hand : e.hands) {
    ASSERT_EQ(hand.speed.size(), e.frames);
    const double fastest = *std::max_element(hand.speed.begin(), hand.speed.end());
    EXPECT_GT(fastest, 0.2) << file << ": the hands move";
    EXPECT_LT(fastest, 15) << file << ": no hand moves faster than a thrown ball";
    for (double v : hand.energy) ASSERT_TRUE(std::isfinite(v)) << file;
  }
  // Gestures proposed on real motion, their phases in order.
  const std::vector<GestureProposal> gestures = propose_gestures(e);
  EXPECT_FALSE(gestures.empty()) << file;
  for (const GestureProposal& g : gestures) {
    EXPECT_LE(g.preparation_start_s, g.stroke_start_s) << file;
    EXPECT_LE(g.stroke_start_s, g.stroke_peak_s) << file;
    EXPECT_LE(g.stroke_peak_s, g.stroke_end_s) << file;
    EXPECT_LE(g.stroke_end_s, g.hold_end_s) << file;
    EXPECT_LE(g.hold_end_s, g.retraction_end_s) << file;
    EXPECT_GT(g.score, 0) << file;
    EXPECT_LE(g.score, 1) << file;
  }
  std::printf("%s: %zu gestures proposed\n", file.c_str(), gestures.size());
}

TEST(Effort, RealMotionCapture) {
  const std::string freeform = "/usr/share/doc/dart/data/c3d/nick_freeform_001.c3d";
  const std::string hands = SWH_SHARED_FIXTURES "/c3d/ART-Human_hands_real_no6dof.c3d";
  if (!fs::exists(freeform) && !fs::exists(hands))
    GTEST_SKIP() << "dart-doc and ../shared are absent: skipped";
  if (fs::exists(freeform)) {
    const Effort e = motion_effort(formats::point_tracks(formats::read_c3d(freeform)));
    expect_plausible(e, freeform);
    EXPECT_EQ(e.hands[0].labels.size(), 5u) << "LOWR, LIWR, LWRE, LIHAND, LOHAND";
  }
  if (fs::exists(hands))
    expect_plausible(motion_effort(formats::point_tracks(formats::read_c3d(hands))), hands);
}

// The shared simulated session's takes: their truth, and the effort of their BVH motion with
// the offset of its first frame on the take's clock.
struct SimulatedTake {
  nlohmann::json truth;
  Effort effort;
  double offset_s = 0;
};

const std::vector<SimulatedTake>& simulated_takes() {
  static const std::vector<SimulatedTake> takes = [] {
    std::vector<SimulatedTake> out;
    for (const auto& entry : fs::directory_iterator(swh::testing::simulated_session())) {
      if (!entry.is_directory()) continue;
      SimulatedTake t;
      t.truth = nlohmann::json::parse(read_file((entry.path() / "truth.json").string()));
      const fs::path bvh = entry.path() / t.truth["streams"]["motion"]["file"].get<std::string>();
      t.effort = motion_effort(motion::joint_tracks(formats::read_bvh(bvh.string())));
      t.offset_s = t.truth["streams"]["motion"]["offset_s"];
      out.push_back(std::move(t));
    }
    return out;
  }();
  return takes;
}

TEST(Effort, PeaksInTheSimulatedStrokes) {
  if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  std::size_t gestures = 0, in_stroke = 0;
  for (const SimulatedTake& take : simulated_takes()) {
    const nlohmann::json& truth = take.truth;
    const Effort& e = take.effort;
    const double offset = take.offset_s;
    for (const nlohmann::json& g : truth["gestures"]) {
      const Side side = g["arm"] == "left" ? Side::left : Side::right;
      const auto hand = std::find_if(e.hands.begin(), e.hands.end(),
                                     [&](const HandEffort& h) { return h.side == side; });
      ASSERT_NE(hand, e.hands.end());
      const double from = g["phases"]["preparation"][0], to = g["phases"]["retraction"][1];
      std::size_t best = 0;
      for (std::size_t f = 0; f < e.frames; ++f) {
        const double t = static_cast<double>(f) / e.rate_hz + offset;
        if (t >= from && t <= to && hand->energy[f] > hand->energy[best]) best = f;
      }
      const double peak = static_cast<double>(best) / e.rate_hz + offset;
      ++gestures;
      in_stroke += peak >= g["phases"]["stroke"][0].get<double>() - 0.1 &&
                   peak <= g["phases"]["stroke"][1].get<double>() + 0.1;
    }
  }
  ASSERT_GT(gestures, 5u);
  std::printf("effort peaks within 100 ms of the stroke: %zu of %zu gestures\n", in_stroke,
              gestures);
  EXPECT_GE(static_cast<double>(in_stroke), 0.8 * static_cast<double>(gestures));
}

TEST(Gestures, ProposalsAgainstTheSimulatedGestures) {
  if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  std::size_t gestures = 0, peaks = 0, boundaries = 0, close_boundaries = 0, proposals = 0;
  double worst_boundary = 0;
  for (const SimulatedTake& take : simulated_takes()) {
    const nlohmann::json& truth = take.truth;
    const double offset = take.offset_s;
    const std::vector<GestureProposal> proposed = propose_gestures(take.effort);
    proposals += proposed.size();
    for (const nlohmann::json& g : truth["gestures"]) {
      const Side side = g["arm"] == "left" ? Side::left : Side::right;
      const double peak = g["stroke_peak_s"];
      const GestureProposal* nearest = nullptr;
      for (const GestureProposal& p : proposed)
        if (p.side == side && (!nearest || std::abs(p.stroke_peak_s + offset - peak) <
                                               std::abs(nearest->stroke_peak_s + offset - peak)))
          nearest = &p;
      ++gestures;
      if (!nearest) continue;
      peaks += std::abs(nearest->stroke_peak_s + offset - peak) <= 0.05;
      const nlohmann::json& ph = g["phases"];
      const std::pair<double, double> pairs[] = {
          {nearest->preparation_start_s, ph["preparation"][0]},
          {nearest->stroke_start_s, ph["stroke"][0]},
          {nearest->stroke_end_s, ph["stroke"][1]},
          {nearest->hold_end_s, ph["hold"][1]},
          {nearest->retraction_end_s, ph["retraction"][1]}};
      for (const auto& [ours, theirs] : pairs) {
        ++boundaries;
        const double error = std::abs(ours + offset - theirs);
        worst_boundary = std::max(worst_boundary, error);
        close_boundaries += error <= 0.1;
      }
    }
  }
  ASSERT_GT(gestures, 5u);
  std::printf(
      "gesture proposals: %zu for %zu gestures; stroke peaks within 50 ms: %zu; phase "
      "boundaries within 100 ms: %zu of %zu (worst %.0f ms)\n",
      proposals, gestures, peaks, close_boundaries, boundaries, 1000 * worst_boundary);
  EXPECT_GE(static_cast<double>(peaks), 0.9 * static_cast<double>(gestures));
  EXPECT_GE(static_cast<double>(close_boundaries), 0.9 * static_cast<double>(boundaries));
  EXPECT_LE(proposals, gestures + gestures / 10) << "retractions and the idle sway are not strokes";
}

TEST(Gestures, TransitionsAtCalmPointsBetweenPhrases) {
  if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  std::size_t transitions = 0, in_strokes = 0, calm = 0;
  for (const SimulatedTake& take : simulated_takes()) {
    const nlohmann::json& truth = take.truth;
    const double offset = take.offset_s;
    std::vector<std::pair<double, double>> phrases;
    for (const nlohmann::json& p : truth["phrases"])
      phrases.push_back({p["start_s"].get<double>() - offset, p["end_s"].get<double>() - offset});
    const std::vector<TransitionPoint> points = propose_transitions(take.effort, phrases);
    ASSERT_EQ(points.size(), 2 * (phrases.size() - 1)) << "one per join and hand";
    for (const TransitionPoint& t : points) {
      ++transitions;
      const double at = t.time_s + offset;
      for (const nlohmann::json& g : truth["gestures"]) {
        const bool same_arm = (g["arm"] == "left") == (t.side == Side::left);
        in_strokes += same_arm && at > g["phases"]["stroke"][0].get<double>() &&
                      at < g["phases"]["stroke"][1].get<double>();
      }
      calm += t.score > 0.9;
    }
  }
  ASSERT_GT(transitions, 10u);
  std::printf("transition points: %zu, in a stroke: %zu, calm (score > 0.9): %zu\n", transitions,
              in_strokes, calm);
  EXPECT_EQ(in_strokes, 0u);
  EXPECT_GE(static_cast<double>(calm), 0.8 * static_cast<double>(transitions));
}

}  // namespace
}  // namespace swh::prosody
