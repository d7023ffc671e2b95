// Planning utterances of the tutor grammar from a unit database that swh built, as a game
// would: the database is made by the swh program (simulate, ingest, align, propose, the
// automatic analyst, db build), so this test binary still links swh_synth alone.
#include "synth/plan.hpp"
#include "synth/psola.hpp"
#include "synth/utterance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "motion/forward_kinematics.hpp"
#include "support/run_program.hpp"
#include "support/tutor_units.hpp"
#include "swh/error.hpp"

namespace swh::synth {
namespace {

namespace fs = std::filesystem;
using swh::testing::tutor_units;

author::Context context(bool contrastive, bool reminder, const std::string& error,
                        const std::string& action) {
  nlohmann::json c = {{"type", "action-error"},
                      {"error-type", error},
                      {"error-action", action},
                      {"info", "board"},
                      {"prev-info", reminder ? "board" : "speed"}};
  if (contrastive) c["contrastive"] = true;
  return author::Context::from_json(c);
}

class Plan : public ::testing::Test {
 protected:
  void SetUp() override {
    if (tutor_units().empty()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
    file_.emplace(unitdb::UnitDatabase::open(tutor_units()));
    library_.emplace(UnitLibrary::load(*file_));
  }
  std::optional<unitdb::UnitDatabase> file_;
  std::optional<UnitLibrary> library_;
};

TEST_F(Plan, EveryContextIsPlannedByEveryStrategyFromTheCandidates) {
  EXPECT_EQ(library_->sounds().size(), 24u);
  EXPECT_EQ(library_->motions().size(), 24u);
  for (std::size_t e = 0; e < library_->network().edges.size(); ++e) {
    const author::Edge& edge = library_->network().edges[e];
    if (edge.empty()) continue;
    const EdgeCandidates& c = library_->candidates(static_cast<int>(e));
    EXPECT_FALSE(c.sounds.empty()) << edge.text();
    // Its own recordings at least, and expressive motions of phrases sharing a function.
    std::size_t own = 0;
    for (const std::size_t m : c.motions) {
      const MotionFeatures& f = library_->motions()[m];
      own += f.origin.edge_id == edge.id;
      if (f.origin.edge_id != edge.id) {
        EXPECT_EQ(f.gesture_class, GestureClass::expressive) << edge.text();
      }
    }
    EXPECT_GE(own, 2u) << edge.text();
    for (const std::size_t s : c.sounds)
      EXPECT_EQ(file_->sound_units()[s].word_key, unitdb::unit_word_key(edge.text()));
  }
  for (const MotionFeatures& m : library_->motions()) {
    ASSERT_FALSE(m.after_end.empty());
    EXPECT_EQ(m.after_end.size(), m.before_start.size());
    // Root-relative poses in metres: a standing performer's joints lie within 2 m of the root.
    for (const Eigen::Vector3f& p : m.after_end) EXPECT_LT(p.norm(), 2.0f);
  }

  // Every strategy plans every context; A* finds DP's optimum.
  std::size_t contexts = 0;
  for (const bool contrastive : {false, true})
    for (const bool reminder : {false, true})
      for (const std::string error : {"late", "early"})
        for (const std::string action : {"grab", "jump"}) {
          const author::Context c = context(contrastive, reminder, error, action);
          PlanOptions o;
          const UtterancePlan dp = plan_utterance(*library_, c, o);
          o.strategy = Strategy::astar;
          const UtterancePlan astar = plan_utterance(*library_, c, o);
          EXPECT_NEAR(astar.total, dp.total, 1e-9) << c.features().dump();
          EXPECT_LE(astar.states_expanded, dp.states);
          // The seed draws the wording too: compare with the optimum of the same wording.
          PlanOptions seeded;
          seeded.seed = 5;
          const double optimum = plan_utterance(*library_, c, seeded).total;
          seeded.strategy = Strategy::sample;
          EXPECT_GE(plan_utterance(*library_, c, seeded).total, optimum - 1e-9);
          seeded.strategy = Strategy::random;
          EXPECT_GE(plan_utterance(*library_, c, seeded).total, optimum - 1e-9);

          // The frame "on that run" may always be left out; it may be said only in contrast.
          ASSERT_TRUE(dp.phrases.size() == 2u || (contrastive && dp.phrases.size() == 3u));
          double sum = 0;
          for (const PlannedPhrase& p : dp.phrases) {
            sum += p.delivery + p.splice.total();
            // A recording of the phrase's own words, whatever edge it was recorded for.
            EXPECT_EQ(file_->sound_unit(library_->sounds()[p.sound].id).word_key,
                      unitdb::unit_word_key(p.text));
            EXPECT_GE(p.delivery, 0);
          }
          EXPECT_NEAR(sum, dp.total, 1e-9) << "the plan reports every term of its total";
          EXPECT_EQ(dp.phrases.back().text,
                    "to " + std::string(action == "grab" ? "grab the board" : "jump off"));
          ++contexts;
        }
  EXPECT_EQ(contexts, 16u);
}

TEST_F(Plan, RecordedLinesWordingsAndImpossibleContexts) {
  // Every take performed its line whole: its own units cost little, so the optimum over that
  // wording can cost no more.
  std::map<std::string, std::map<int, std::size_t>> takes;  // take -> phrase -> sound
  for (std::size_t s = 0; s < library_->sounds().size(); ++s)
    takes[library_->sounds()[s].origin.take][library_->sounds()[s].origin.phrase] = s;
  ASSERT_EQ(takes.size(), 8u);
  for (const auto& [take, phrases] : takes) {
    author::Path path;
    for (const auto& [phrase, sound] : phrases)
      path.push_back(library_->network().find_edge(library_->sounds()[sound].origin.edge_id));
    const SelectionProblem problem = selection_problem(*library_, path, CostWeights{});
    std::vector<std::size_t> sounds, motions;
    std::size_t p = 0;
    for (const auto& [phrase, sound] : phrases) {
      const EdgeCandidates& c = library_->candidates(path[p++]);
      for (std::size_t i = 0; i < c.sounds.size(); ++i)
        if (c.sounds[i] == sound) sounds.push_back(i);
      for (std::size_t i = 0; i < c.motions.size(); ++i) {
        const unitdb::UnitOrigin& o = library_->motions()[c.motions[i]].origin;
        if (o.take == take && o.phrase == phrase) motions.push_back(i);
      }
    }
    ASSERT_EQ(sounds.size(), phrases.size()) << take;
    ASSERT_EQ(motions.size(), phrases.size()) << take;
    const double own = selection_cost(problem, sounds, motions);
    // No splice (each phrase follows its own), only the warp that lays the recorded strokes,
    // up to ~50 ms off the accents, on them.
    EXPECT_LT(own, 1.0) << take;
    EXPECT_LE(select_dp(problem).cost, own + 1e-9) << take;
    EXPECT_NEAR(select_astar(problem).cost, select_dp(problem).cost, 1e-9) << take;
  }

  // Choosing the wording too is never worse than any one wording: in contrast and as a
  // reminder, "on that run" and "still" may each be said or left out (four wordings).
  const author::Context c = context(true, true, "early", "jump");
  PlanOptions o;
  o.wordings = 16;
  const UtterancePlan joint = plan_utterance(*library_, c, o);
  EXPECT_EQ(joint.wordings_planned, 4u);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    PlanOptions one;
    one.seed = seed;
    EXPECT_LE(joint.total, plan_utterance(*library_, c, one).total + 1e-9);
  }

  // A context no utterance fits is explained.
  try {
    plan_utterance(*library_, author::Context::from_json({{"type", "praise"}}), {});
    FAIL() << "planned an utterance the grammar does not allow";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::not_found);
    EXPECT_NE(e.message().find("closest fails"), std::string::npos) << e.message();
  }
  EXPECT_THROW(parse_strategy("greedy"), Error);
}

TEST_F(Plan, TheCommandsPlanAndCompareStrategies) {
  using swh::testing::run_program;
  const std::string ctx =
      R"({"type": "action-error", "error-type": "late", "error-action": "grab"})";
  swh::testing::ProgramResult r = run_program({SWH_BINARY, "synth", "plan", "--db", tutor_units(),
                                               "-c", ctx, "--strategy", "astar", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json plan = nlohmann::json::parse(r.out);
  PlanOptions o;
  o.strategy = Strategy::astar;
  EXPECT_NEAR(plan["total"].get<double>(),
              plan_utterance(*library_, author::Context::parse(ctx), o).total, 1e-9);
  ASSERT_EQ(plan["phrases"].size(), 2u);
  EXPECT_EQ(plan["phrases"][1]["text"], "to grab the board");
  EXPECT_TRUE(plan["phrases"][1]["splice"].contains("pitch"));

  std::map<std::string, nlohmann::json> batch;
  for (const char* strategy : {"dp", "sample", "random"}) {
    r = run_program({SWH_BINARY, "synth", "batch", "--db", tutor_units(), "--contexts",
                     SWH_PROJECT_FIXTURES "/grammars/tutor-contexts.jsonl", "--strategy", strategy,
                     "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    batch[strategy] = nlohmann::json::parse(r.out);
    EXPECT_EQ(batch[strategy]["plans"], 160) << strategy;
    EXPECT_TRUE(batch[strategy]["failed"].empty()) << strategy;
  }
  // The paper's trade-off: random realisation varies most and costs most; sampling varies more
  // than the optimum at a cost close to it.
  EXPECT_GT(batch["random"]["median_total"].get<double>(),
            5 * batch["sample"]["median_total"].get<double>());
  EXPECT_GE(batch["sample"]["median_total"].get<double>(),
            batch["dp"]["median_total"].get<double>());
  EXPECT_GT(batch["random"]["sound_patterns"].get<int>(), batch["dp"]["sound_patterns"].get<int>());
  EXPECT_GT(batch["sample"]["sound_patterns"].get<int>(), batch["dp"]["sound_patterns"].get<int>());

  r = run_program(
      {SWH_BINARY, "synth", "plan", "--db", tutor_units(), "-c", ctx, "--strategy", "greedy"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  r = run_program({SWH_BINARY, "synth", "plan", "--db", tutor_units(), "-c", R"({"type": "x"})"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("closest fails"), std::string::npos) << r.err;
}

TEST_F(Plan, RealizedUtterancesMeetEmphasisWithEmphasis) {
  std::size_t bridged = 0, blended = 0;
  for (const author::Context& c :
       {context(true, true, "late", "grab"), context(false, false, "early", "jump")}) {
    for (const Strategy strategy : {Strategy::dp, Strategy::random}) {
      PlanOptions o;
      o.strategy = strategy;
      o.seed = 3;
      const UtterancePlan plan = plan_utterance(*library_, c, o);
      const Realization u = realize(*file_, *library_, plan, {});
      const nlohmann::json timeline = nlohmann::json::parse(u.timeline.to_json());
      const std::string what = c.features().dump() + " " + strategy_name(strategy);
      ASSERT_EQ(u.speech.phrases.size(), plan.phrases.size());
      EXPECT_EQ(u.speech.sample_rate, 48000);
      EXPECT_EQ(timeline["context"], c.features()) << "the timeline says what it was for";
      // The motion's first and last effort peaks land on the speech's first and last pitch
      // peaks: the warp's landmarks.
      for (std::size_t p = 0; p < plan.phrases.size(); ++p) {
        const SpokenPhrase& spoken = u.speech.phrases[p];
        const MotionFeatures& m = library_->motions()[plan.phrases[p].motion];
        EXPECT_NEAR(u.motion.warps[p].to_target(m.first_peak_s), spoken.first_peak_s, 1e-6) << what;
        EXPECT_NEAR(u.motion.warps[p].to_target(m.last_peak_s), spoken.last_peak_s, 1e-6) << what;
        if (p > 0) {
          EXPECT_GT(spoken.start_s, u.speech.phrases[p - 1].end_s) << what;
        }
        // Inside a phrase the speech is its recording, its pitch moved and its loudness matched.
        const unitdb::SoundUnit unit =
            file_->sound_unit(library_->sounds()[plan.phrases[p].sound].id);
        std::vector<float> recorded = file_->sound_samples(unit.id);
        if (spoken.pitch_factor != 1) {
          recorded = shift_pitch(recorded, file_->sound_epochs(unit.id),
                                 unit.max_period_s * unit.sample_rate, spoken.pitch_factor);
        }
        const double offset = spoken.start_s - unit.phrase_start_s;
        const float gain = static_cast<float>(std::pow(10.0, spoken.gain_db / 20));
        for (double t = spoken.start_s + 0.05; t < spoken.end_s - 0.05; t += 0.0371) {
          const auto out_index = static_cast<std::size_t>(std::llround(t * 48000));
          const auto clip_index = static_cast<std::size_t>(std::llround((t - offset) * 48000));
          ASSERT_NEAR(u.speech.samples[out_index], recorded[clip_index] * gain, 1e-6) << what;
        }
      }
      // The utterance's first and last motion is never played faster than the limit: the
      // speech got silence where it would have been.
      const double limit = std::log(MotionOptions{}.max_speedup);
      EXPECT_GE(u.motion.warps.front().log_rates().front(), -limit - 1e-9) << what;
      EXPECT_GE(u.motion.warps.back().log_rates().back(), -limit - 1e-9) << what;
      EXPECT_LE(u.motion.silence_before_s, 1e-9) << what;
      EXPECT_LE(u.motion.silence_after_s, 1e-9) << what;
      // A frame per 1/120 s of speech, every value finite; the timeline's gestures in order.
      EXPECT_EQ(u.motion.bvh.frame_count,
                static_cast<std::size_t>(std::ceil(u.speech.duration_s() * 120)));
      for (const double v : u.motion.bvh.values) ASSERT_TRUE(std::isfinite(v));
      for (const nlohmann::json& phrase : timeline["phrases"]) {
        const nlohmann::json& g = phrase["gesture"];
        ASSERT_TRUE(g.contains("stroke")) << phrase.dump();
        EXPECT_NEAR(g["stroke"].get<double>(), phrase["playback_window_s"][0].get<double>(), 1e-6);
        double before = -1;
        for (const char* point :
             {"start", "ready", "strokeStart", "stroke", "strokeEnd", "relax", "end"}) {
          if (!g.contains(point)) continue;
          EXPECT_GE(g[point].get<double>(), before - 1e-6) << point << " " << phrase.dump();
          before = g[point].get<double>();
        }
      }
      // Across each blend the planted foot stays (nearly) where it was: no skating.
      const formats::BvhMotion& bvh = u.motion.bvh;
      int left = bvh.joint_index("LeftFoot"), right = bvh.joint_index("RightFoot");
      ASSERT_GE(left, 0);
      ASSERT_GE(right, 0);
      for (const double centre : u.motion.blend_centres_s) {
        const auto frame = [&](double t) {
          return static_cast<std::size_t>(
              std::clamp(std::llround(t * 120), 0LL, static_cast<long long>(bvh.frame_count - 1)));
        };
        const motion::BvhPose a = motion::forward_kinematics(bvh, frame(centre - 0.1));
        const motion::BvhPose b = motion::forward_kinematics(bvh, frame(centre + 0.1));
        const int planted = a.positions[static_cast<std::size_t>(left)].y() <
                                    a.positions[static_cast<std::size_t>(right)].y()
                                ? left
                                : right;
        Eigen::Vector3d moved = b.positions[static_cast<std::size_t>(planted)] -
                                a.positions[static_cast<std::size_t>(planted)];
        moved.y() = 0;
        EXPECT_LT(moved.norm(), 5.0) << what << ": the planted foot slid (skeleton units, cm)";
      }
      // Where the recording bridges a join, the motion plays on without a jump: no joint moves
      // further in a frame there than the recording's fastest hand does.
      for (std::size_t join = 0; join < u.motion.bridged.size(); ++join) {
        blended += !u.motion.bridged[join];
        if (!u.motion.bridged[join]) continue;
        ++bridged;
        const auto centre = static_cast<std::size_t>(u.motion.blend_centres_s[join] * 120);
        const motion::BvhPose a = motion::forward_kinematics(bvh, centre - 1);
        const motion::BvhPose b = motion::forward_kinematics(bvh, centre + 1);
        for (std::size_t j = 0; j < a.positions.size(); ++j)
          EXPECT_LT((b.positions[j] - a.positions[j]).norm(), 4.0) << what << " joint " << j;
      }
      // Written out and read back.
      const std::string stem =
          (fs::temp_directory_path() / ("swh_utterance_" + std::to_string(::getpid()))).string();
      write_utterance(u, stem);
      EXPECT_EQ(formats::read_bvh(stem + ".bvh").frame_count, bvh.frame_count);
      // Measured again in the motion written out, each gesture's stroke is where the speech's
      // first pitch peak is: swh's own stroke proposer finds it there.
      const swh::testing::ProgramResult measured =
          swh::testing::run_program({SWH_BINARY, "gestures", stem + ".bvh", "--json"});
      ASSERT_EQ(measured.exit_code, 0) << measured.err;
      const nlohmann::json strokes = nlohmann::json::parse(measured.out)["gestures"];
      for (const nlohmann::json& phrase : timeline["phrases"]) {
        const double peak = phrase["playback_window_s"][0].get<double>();
        double nearest = 1e9;
        for (const nlohmann::json& g : strokes)
          if (g["side"] == phrase["gesture"]["side"])
            nearest = std::min(nearest, std::abs(g["stroke_peak_s"].get<double>() - peak));
        EXPECT_LT(nearest, 0.05) << what << ": " << phrase["text"];
      }
      EXPECT_GT(fs::file_size(stem + ".wav"), u.speech.samples.size() * 4);
      EXPECT_EQ(nlohmann::json::parse(swh::testing::slurp_file(stem + ".json"))["phrases"].size(),
                plan.phrases.size());
      for (const char* ext : {".wav", ".bvh", ".json"}) fs::remove(stem + ext);
    }
  }
  EXPECT_GT(bridged, 0u) << "the optimum plays recorded lines through";
  EXPECT_GT(blended, 0u) << "random choices blend";
}

// The f0 of the voiced frame nearest `time_s` within 25 ms in swh's own pitch track of `wav`
// (0 when there is none).
class MeasuredPitch {
 public:
  explicit MeasuredPitch(const std::string& wav) {
    const swh::testing::ProgramResult r =
        swh::testing::run_program({SWH_BINARY, "pitch", wav, "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    frames_ = nlohmann::json::parse(r.out)["frames"];
  }
  double at(double time_s) const {
    double best = 0, distance = 0.025;
    for (const nlohmann::json& f : frames_) {
      const double d = std::abs(f["time_s"].get<double>() - time_s);
      if (f["f0_hz"].get<double>() > 0 && d <= distance) {
        distance = d;
        best = f["f0_hz"].get<double>();
      }
    }
    return best;
  }

 private:
  nlohmann::json frames_;
};

TEST_F(Plan, PitchErrorsAreSpreadOverTheSentenceByPsola) {
  std::size_t shifted = 0, peaks = 0, peaks_on_target = 0, peaks_moved = 0, joins = 0,
              joins_met = 0;
  const std::string stem =
      (fs::temp_directory_path() / ("swh_pitch_" + std::to_string(::getpid()))).string();
  for (const author::Context& c :
       {context(true, true, "late", "grab"), context(false, false, "early", "jump"),
        context(false, true, "late", "jump")}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      PlanOptions o;
      o.strategy = Strategy::random;
      o.seed = seed;
      const UtterancePlan plan = plan_utterance(*library_, c, o);
      const double limit = SpliceOptions{}.max_pitch_shift_semitones;
      const std::vector<double> factors = pitch_factors(*library_, plan, limit);
      ASSERT_EQ(factors.size(), plan.phrases.size());
      // Centred on the sentence's register, never beyond the limit, and where the limit did
      // not scale them, every join's error met exactly.
      double mean = 0, largest = 0;
      for (const double f : factors) {
        mean += std::log(f) / static_cast<double>(factors.size());
        largest = std::max(largest, std::abs(12 * std::log2(f)));
      }
      EXPECT_NEAR(mean, 0, 1e-12);
      EXPECT_LE(largest, limit + 1e-9);
      for (std::size_t p = 1; p < plan.phrases.size() && largest < limit - 1e-9; ++p) {
        const double ratio =
            join_pitch_ratio(*library_, plan.phrases[p - 1].sound, plan.phrases[p].sound);
        EXPECT_NEAR(std::log(factors[p] / factors[p - 1]), -std::log(ratio), 1e-12);
      }
      // Realised and measured again: each pitch peak's voice is the recording's times the
      // phrase's factor, and across each join the next peak meets the one that followed the
      // previous sound in its recording.
      const Realization u = realize(*file_, *library_, plan, {});
      write_utterance(u, stem);
      const MeasuredPitch measured(stem + ".wav");
      for (std::size_t p = 0; p < plan.phrases.size(); ++p) {
        const SpokenPhrase& spoken = u.speech.phrases[p];
        EXPECT_NEAR(spoken.pitch_factor, factors[p],
                    std::abs(factors[p] - 1) < 6e-4 ? 6e-4 : 1e-12);
        shifted += spoken.pitch_factor != 1;
        const unitdb::SoundUnit unit =
            file_->sound_unit(library_->sounds()[plan.phrases[p].sound].id);
        for (std::size_t k = 0; k < unit.peaks.size(); ++k) {
          const double heard = measured.at(spoken.peaks_s[k]);
          if (heard <= 0 || unit.peaks[k].value <= 0) continue;
          ++peaks;
          peaks_moved += std::abs(spoken.pitch_factor - 1) > 0.03;  // beyond the tolerance
          const double wanted = unit.peaks[k].value * spoken.pitch_factor;
          peaks_on_target += std::abs(heard - wanted) <= 0.03 * wanted;
        }
        const SoundFeatures& before = library_->sounds()[plan.phrases[p > 0 ? p - 1 : 0].sound];
        if (p == 0 || largest >= limit - 1e-9 || before.next_peak_f0_hz <= 0 ||
            library_->contiguous_sounds(plan.phrases[p - 1].sound, plan.phrases[p].sound))
          continue;
        const double heard = measured.at(spoken.first_peak_s);
        if (heard <= 0) continue;
        ++joins;
        const double wanted = before.next_peak_f0_hz * u.speech.phrases[p - 1].pitch_factor;
        joins_met += std::abs(heard - wanted) <= 0.05 * wanted;
      }
    }
  }
  for (const char* ext : {".wav", ".bvh", ".json"}) fs::remove(stem + ext);
  std::printf(
      "%zu phrases shifted; %zu of %zu peaks (%zu moved by over 3%%) within 3%% of "
      "recording x factor; %zu of %zu joins within 5%% of the pitch that followed in the "
      "recording\n",
      shifted, peaks_on_target, peaks, peaks_moved, joins_met, joins);
  EXPECT_GT(shifted, 5u) << "random plans join renditions whose pitch differs";
  EXPECT_GT(peaks_moved, 5u) << "too few shifts to tell PSOLA from doing nothing";
  EXPECT_GE(static_cast<double>(peaks_on_target), 0.9 * static_cast<double>(peaks));
  EXPECT_GT(joins, 5u);
  EXPECT_GE(static_cast<double>(joins_met), 0.8 * static_cast<double>(joins));
  // Turned off, the speech is the recordings' own pitch.
  PlanOptions o;
  o.strategy = Strategy::random;
  o.seed = 2;
  RealizeOptions off;
  off.speech.adjust_pitch = false;
  for (const SpokenPhrase& p :
       realize(*file_, *library_, plan_utterance(*library_, context(true, true, "late", "grab"), o),
               off)
           .speech.phrases)
    EXPECT_EQ(p.pitch_factor, 1.0);
}

}  // namespace
}  // namespace swh::synth
