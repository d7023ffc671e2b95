// swh synth plan: the units chosen for one application context, with every cost term;
// swh synth batch: many plans over many contexts and the paper's variety statistics
// (synth/plan.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/swh/cli.hpp"
#include "author/context.hpp"
#include "core/file.hpp"
#include "synth/batch.hpp"
#include "synth/plan.hpp"
#include "synth/plan_json.hpp"
#include "synth/utterance.hpp"

namespace swh::cli {
namespace {

struct PlanArgs {
  std::string db, strategy = "dp";
  std::uint64_t seed = 1;
  std::size_t wordings = 0, beam = 0;
  double spread = 0.3;
  synth::PlanOptions options() const {
    synth::PlanOptions o;
    o.strategy = synth::parse_strategy(strategy);
    o.seed = seed;
    o.wordings = wordings;
    o.beam = beam;
    o.spread = spread;
    return o;
  }
};

void add_plan_options(CLI::App* cmd, PlanArgs& args) {
  cmd->add_option("--db", args.db, "the unit database (swh db build)")->required();
  cmd->add_option("--strategy", args.strategy, "dp, astar, sample or random")
      ->capture_default_str();
  cmd->add_option("--seed", args.seed, "draws the wording, the sample or the random choice")
      ->capture_default_str();
  cmd->add_option("--wordings", args.wordings,
                  "choose the wording too, among up to this many (0: drawn with the seed)");
  cmd->add_option("--beam", args.beam, "dp: keep this many states per phrase (0: exact)");
  cmd->add_option("--spread", args.spread, "sample: the perturbation of each cost term")
      ->capture_default_str();
}

// --context: JSON text as given, or the file it names.
author::Context context_argument(const std::string& given) {
  const bool text = given.find('{') != std::string::npos;
  return author::Context::parse(text ? given : read_file(given), text ? "--context" : given);
}

void add_synth_plan(CLI::App* synth, GlobalOptions& options) {
  struct Args {
    PlanArgs plan;
    std::string context;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = synth->add_subcommand("plan", "Choose the units for one application context");
  add_plan_options(cmd, args->plan);
  cmd->add_option("--context,-c", args->context, "the context: a JSON file, or JSON text")
      ->required();
  cmd->add_flag("--json", options.json, "print {strategy, total, ..., phrases[...]}");
  cmd->footer(
      "Examples:\n  swh synth plan --db units.sqlite --context ctx.json\n"
      "  swh synth plan --db units.sqlite -c '{\"type\": \"action-error\", \"error-type\": "
      "\"late\", \"error-action\": \"grab\"}' --strategy astar --json\n"
      "Prints each phrase's chosen sound and motion (their take and phrase), the delivery cost\n"
      "and the splice's joints, pitch and outside terms. Exit code 0; 1 for a context that is\n"
      "not JSON or a bad strategy; 3 when no utterance fits the context or a phrase has no unit.");
  cmd->callback([args, &options] {
    unitdb::UnitDatabase file = unitdb::UnitDatabase::open(args->plan.db);
    const synth::UnitLibrary library = synth::UnitLibrary::load(file);
    const author::Context context = context_argument(args->context);
    const synth::UtterancePlan plan = synth::plan_utterance(library, context, args->plan.options());
    if (options.json) {
      print_json(synth::plan_json(library, plan));
      return;
    }
    std::printf("%s: total %.3f (%zu of %zu states expanded)\n", plan.strategy.c_str(), plan.total,
                plan.states_expanded, plan.states);
    for (const synth::PlannedPhrase& p : plan.phrases) {
      const synth::SoundFeatures& s = library.sounds()[p.sound];
      const synth::MotionFeatures& m = library.motions()[p.motion];
      std::printf("  %-28s sound %s/%d  motion %s/%d %-11s  delivery %.3f", p.text.c_str(),
                  s.origin.take.c_str(), s.origin.phrase, m.origin.take.c_str(), m.origin.phrase,
                  m.gesture_class ? std::string(kGestureClassNames[*m.gesture_class]).c_str() : "-",
                  p.delivery);
      if (&p != &plan.phrases.front())
        std::printf("  splice joints %.3f pitch %.3f outside %.3f", p.splice.joints, p.splice.pitch,
                    p.splice.outside);
      std::printf("\n");
    }
  });
}

void add_synth_batch(CLI::App* synth, GlobalOptions& options) {
  struct Args {
    PlanArgs plan;
    std::string contexts;
    std::size_t per_context = 10;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = synth->add_subcommand(
      "batch", "Plan many utterances over many contexts: units used, variety, scores");
  add_plan_options(cmd, args->plan);
  cmd->add_option("--contexts", args->contexts, "contexts: JSON Lines or a JSON array")->required();
  cmd->add_option(
         "--per-context", args->per_context,
         "utterances planned per context (seeds 1…N, each context on its own random stream)")
      ->capture_default_str();
  cmd->add_flag("--json", options.json,
                "print {plans, failed[], sound_units_used, motion_units_used, sound_patterns, "
                "motion_patterns, median_total, ...}");
  cmd->footer(
      "Example:\n  swh synth batch --db units.sqlite --contexts fixtures/grammars/"
      "tutor-contexts.jsonl --strategy sample\n"
      "The paper's comparison (section 4): how many distinct units and patterns of units each\n"
      "strategy uses and the median score of its utterances. Exit code 0; 1 for a contexts\n"
      "file that is not JSON; 3 when it or the database does not exist.");
  cmd->callback([args, &options] {
    unitdb::UnitDatabase file = unitdb::UnitDatabase::open(args->plan.db);
    const synth::UnitLibrary library = synth::UnitLibrary::load(file);
    const std::vector<author::Context> contexts = author::load_contexts(args->contexts);
    const auto progress = progress_line(options);
    const synth::BatchStatistics s =
        synth::plan_batch(library, contexts, args->plan.options(), args->per_context,
                          [&](std::size_t done, std::size_t total) {
                            if (progress)
                              progress("planned " + std::to_string(done) + " of " +
                                       std::to_string(total) + " contexts");
                          });
    if (options.json) {
      print_json(s.to_json());
      return;
    }
    std::printf(
        "%s: %zu utterances for %zu contexts (%zu without any)\n"
        "  sound units used %zu of %zu, motion units used %zu of %zu\n"
        "  distinct patterns: %zu of sounds, %zu of motions\n"
        "  total cost: median %.3f, best %.3f, worst %.3f\n",
        s.strategy.c_str(), s.plans, s.contexts, s.failed.size(), s.sound_units_used, s.sound_units,
        s.motion_units_used, s.motion_units, s.sound_patterns, s.motion_patterns, s.median_total,
        s.best_total, s.worst_total);
    for (const synth::BatchFailure& f : s.failed)
      std::printf("  no utterance: %s\n", f.error.c_str());
  });
}

}  // namespace

void add_synth_commands(CLI::App& app, GlobalOptions& options) {
  struct Args {
    PlanArgs plan;
    std::string context, out = ".";
    bool keep_pitch = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* synth = app.add_subcommand(
      "synth", "Synthesize an utterance for a context: audio, skeleton motion, timeline");
  synth->require_subcommand(0, 1);
  add_plan_options(synth, args->plan);
  synth->get_option("--db")->required(false);
  synth->add_option("--context,-c", args->context, "the context: a JSON file, or JSON text");
  synth->add_option("--out,-o", args->out, "the folder for utterance.wav, .bvh and .json")
      ->capture_default_str();
  synth->add_flag("--keep-pitch", args->keep_pitch,
                  "leave every phrase at its recorded pitch (no TD-PSOLA)");
  synth->add_flag("--json", options.json, "print the timeline");
  synth->footer(
      "Examples:\n  swh synth --db units.sqlite --context ctx.json --out out/\n"
      "  swh synth --db units.sqlite -c '{\"type\": \"action-error\", \"error-type\": \"late\", "
      "\"error-action\": \"grab\"}' --strategy sample --seed 4 --out out/\n"
      "  swh synth plan ... | swh synth batch ...   (see their --help)\n"
      "Writes out/utterance.wav (the recordings' rate, float), utterance.bvh (the recorded\n"
      "skeleton) and utterance.json (phrases, words, chosen units, costs, pitch peaks, each\n"
      "gesture's BML sync points). Exit code 0; 1 for a context that is not JSON; 2 without\n"
      "--db and --context; 3 when no utterance fits the context; 4 when out/ is not writable.");
  add_synth_plan(synth, options);
  add_synth_batch(synth, options);
  synth->callback([synth, args, &options] {
    if (!synth->get_subcommands().empty()) return;
    if (args->plan.db.empty() || args->context.empty())
      throw CLI::RequiredError("--db and --context (or a subcommand: plan, batch)");
    unitdb::UnitDatabase file = unitdb::UnitDatabase::open(args->plan.db);
    const synth::UnitLibrary library = synth::UnitLibrary::load(file);
    const author::Context context = context_argument(args->context);
    const synth::UtterancePlan plan = synth::plan_utterance(library, context, args->plan.options());
    synth::RealizeOptions realize;
    realize.speech.adjust_pitch = !args->keep_pitch;
    const synth::Realization u = synth::realize(file, library, plan, realize);
    make_folder(args->out);
    const std::string stem = (std::filesystem::path(args->out) / "utterance").string();
    synth::write_utterance(u, stem);
    if (options.json) {
      std::fputs(u.timeline.to_json().c_str(), stdout);
      return;
    }
    std::printf("%s.wav, %s.bvh, %s.json: %.2f s, %zu phrases, total cost %.3f (%s)\n",
                stem.c_str(), stem.c_str(), stem.c_str(), u.speech.duration_s(),
                plan.phrases.size(), plan.total, plan.strategy.c_str());
    for (const TimelinePhrase& p : u.timeline.phrases) {
      std::printf("  %6.2f–%5.2f s  %-28s stroke at %.2f s, pitch peak at %.2f s, pitch %+.2f st\n",
                  p.start_s, p.end_s, p.text.c_str(), p.gesture.stroke.value_or(NAN),
                  p.playback_start_s, 12 * std::log2(p.pitch_factor));
    }
  });
}

}  // namespace swh::cli
