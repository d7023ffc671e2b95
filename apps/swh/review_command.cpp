// swh propose: proposals for a session's analysts (review/session_proposals.hpp); swh plot: the
// picture of one take they would rather look at than read (review/take_plot.hpp).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/swh/cli.hpp"
#include "apps/swh/store_options.hpp"
#include "core/file.hpp"
#include "ingest/take_ingest.hpp"
#include "review/agreement.hpp"
#include "review/review_eaf.hpp"
#include "review/review_status.hpp"
#include "review/review_status_json.hpp"
#include "review/review_textgrid.hpp"
#include "review/session_proposals.hpp"
#include "review/session_proposals_json.hpp"
#include "review/take_plot.hpp"
#include "simulate/demo_analyst.hpp"
#include "simulate/session_score.hpp"
#include "store/session.hpp"

namespace swh::cli {
namespace {

void add_propose_command(CLI::App& app, GlobalOptions& options) {
  struct Args {
    std::string session, take, store;
    bool force = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "propose", "Propose pitch accents, gesture strokes, phases and transitions for analysts");
  cmd->add_option("--session,-s", args->session, "the session whose aligned takes are proposed")
      ->required();
  cmd->add_option("--take", args->take, "this take only, e.g. L003_T02");
  cmd->add_flag("--force", args->force, "propose again what this version already proposed");
  add_store_option(cmd, args->store);
  cmd->add_flag("--json", options.json, "print what was proposed per take as JSON");
  cmd->footer(
      "Examples:\n  swh propose --session day1\n  swh propose --session day1 --take L003_T02 "
      "--json\n"
      "Run after `swh align --session`. Every proposal is stored in the catalog as proposed,\n"
      "with the proposer's version and score; a take in which analysts changed anything is\n"
      "left as it is, even with --force. Exit code 0; 3 when the session or take is unknown.");
  cmd->callback([args, &options] {
    store::Store store = open_store(args->store, store::Store::Mode::read_write);
    review::SessionProposeOptions o;
    if (!args->take.empty()) o.take = args->take;
    o.force = args->force;
    const std::vector<review::TakeProposals> done =
        review::propose_session(store, args->session, o, progress_line(options));
    if (options.json) {
      print_json({{"proposer", review::kProposerVersion}, {"takes", done}});
      return;
    }
    for (const review::TakeProposals& t : done) {
      if (t.proposed) {
        std::printf("%s: %zu phrases, %zu accents, %zu strokes, %zu transitions\n", t.take.c_str(),
                    t.phrases, t.accents, t.strokes, t.transitions);
      } else {
        std::printf("%s: %s\n", t.take.c_str(),
                    t.skipped ? "already proposed by this version" : "not proposed");
      }
      for (const std::string& n : t.notes) std::printf("    %s\n", n.c_str());
    }
  });
}

void add_plot_command(CLI::App& app, GlobalOptions& options) {
  struct Args {
    std::string session, take, store, out;
    review::PlotOptions plot;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "Draw a take for its analysts: sound, pitch, tiers, effort, proposals");
  cmd->add_option("--session,-s", args->session,
                  "the take's session (may be left out when the store has only one)");
  cmd->add_option("--take", args->take, "the take, e.g. L003_T02")->required();
  cmd->add_option("--out,-o", args->out, "the PNG to write (default: the take's name .png)");
  cmd->add_option("--from", args->plot.from_s, "start of the span shown, s")->capture_default_str();
  cmd->add_option("--to", args->plot.to_s, "end of the span shown, s (default: the take's end)");
  cmd->add_option("--width", args->plot.width, "pixels across")->capture_default_str();
  add_store_option(cmd, args->store);
  cmd->add_flag("--json", options.json, "print {take, file, proposals, notes}");
  cmd->footer(
      "Examples:\n  swh plot --session day1 --take L003_T02\n"
      "  swh plot --take L001_T01                 # the store's only session\n"
      "  swh plot -s day1 --take L003_T02 --from 1.5 --to 4 -o detail.png\n"
      "Shows the latest proposals of the take (`swh propose`) with their states.");
  cmd->callback([args, &options] {
    store::Store store = open_store(args->store, store::Store::Mode::read_only);
    store::Catalog& catalog = store.catalog();
    const store::TakeRecord take =
        store::require_take(catalog, store::session_or_only(store, args->session), args->take);
    const review::TakeAnalysis analysis = review::analyse_take(store, take);
    std::vector<store::ProposalRecord> proposals;
    if (std::optional<store::ProposalRunRecord> run = catalog.proposals().latest_run(take.id)) {
      proposals = catalog.proposals().of_run(run->id);
    }
    const std::string out = args->out.empty() ? take.name + ".png" : args->out;
    review::write_take_plot(analysis, proposals, out, args->plot);
    if (options.json) {
      print_json({{"take", take.name},
                  {"file", out},
                  {"proposals", proposals.size()},
                  {"notes", analysis.notes}});
    } else {
      std::printf("%s: %s (%zu proposals)\n", take.name.c_str(), out.c_str(), proposals.size());
      for (const std::string& n : analysis.notes) std::printf("    %s\n", n.c_str());
    }
  });
}

struct ReviewTakeArgs {
  std::string session, take, store;
};

// The store and the take the arguments name.
struct StoredTake {
  store::Store store;
  store::TakeRecord take;
};

StoredTake open_take(const ReviewTakeArgs& args, store::Store::Mode mode) {
  store::Store store = open_store(args.store, mode);
  store::TakeRecord take =
      store::require_take(store.catalog(), store::require_session(store, args.session), args.take);
  return {std::move(store), std::move(take)};
}

void add_take_options(CLI::App* cmd, ReviewTakeArgs& args) {
  cmd->add_option("--session,-s", args.session, "the session")->required();
  cmd->add_option("--take", args.take, "the take, e.g. L003_T02")->required();
  add_store_option(cmd, args.store);
}

void add_review_export(CLI::App* review, GlobalOptions& options) {
  struct Args : ReviewTakeArgs {
    std::string out = ".";
    std::string format = "textgrid";
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = review->add_subcommand("export", "Write a take for review in Praat or ELAN");
  add_take_options(cmd, *args);
  cmd->add_option("--out,-o", args->out, "the folder to write into")->capture_default_str();
  cmd->add_option("--format,-f", args->format, "textgrid (Praat) or eaf (ELAN)")
      ->check(CLI::IsMember({"textgrid", "eaf"}))
      ->capture_default_str();
  cmd->add_flag("--json", options.json, "print {take, file, audio, effort, items}");
  cmd->footer(
      "Examples:\n  swh review export -s day1 --take L001_T01 --out ~/review\n"
      "  swh review export -s day1 --take L001_T01 --format eaf --out ~/review\n"
      "Writes L001_T01.TextGrid (or .eaf, with the effort curves as L001_T01_effort.csv) and\n"
      "the take's recorder audio L001_T01.wav beside it: open them in Praat or ELAN. Move\n"
      "points, begin a label with ok or x, delete or add points, give a phrase's gesture class\n"
      "(d or e; in ELAN from its vocabulary); then `swh review import`. Leave the \"swh\" tier.");
  cmd->callback([args, &options] {
    auto [store, take] = open_take(*args, store::Store::Mode::read_only);
    const review::TakeAnalysis analysis = review::analyse_take(store, take);
    const std::vector<store::AnnotationState> items =
        store.catalog().annotations().of_take(take.id);
    make_folder(args->out);
    const std::filesystem::path folder = std::filesystem::absolute(args->out);
    const std::string audio = (folder / (take.name + ".wav")).string();
    std::filesystem::copy_file(analysis.audio_path, audio,
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::permissions(audio, std::filesystem::perms::owner_write,
                                 std::filesystem::perm_options::add);
    std::string file, effort;
    if (args->format == "eaf") {
      file = (folder / (take.name + ".eaf")).string();
      effort = (folder / (take.name + "_effort.csv")).string();
      const review::EafExport e = review::review_eaf(
          analysis, items, args->session, review::take_media(store, analysis, audio), effort);
      write_file(file, e.eaf);
      if (e.effort_csv.empty()) {
        effort.clear();
      } else {
        write_file(effort, e.effort_csv);
      }
    } else {
      file = (folder / (take.name + ".TextGrid")).string();
      write_file(file, review::review_textgrid(analysis, items, args->session));
    }
    if (options.json) {
      print_json({{"take", take.name},
                  {"file", file},
                  {"audio", audio},
                  {"effort", effort},
                  {"items", items.size()}});
    } else {
      std::printf("%s: %s (%zu items), %s%s\n", take.name.c_str(), file.c_str(), items.size(),
                  audio.c_str(), effort.empty() ? "" : (", " + effort).c_str());
    }
  });
}

void add_review_import(CLI::App* review, GlobalOptions& options) {
  struct Args : ReviewTakeArgs {
    std::string file, analyst;
    bool dry_run = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd =
      review->add_subcommand("import", "Read an edited TextGrid or EAF back as analysts' changes");
  cmd->add_option("file", args->file, "the edited TextGrid or EAF")->required();
  add_take_options(cmd, *args);
  cmd->add_option("--analyst,-a", args->analyst, "who made the edits")->required();
  cmd->add_flag("--dry-run,-n", args->dry_run, "print the changes, store nothing");
  cmd->add_flag("--json", options.json, "print {take, changes[...], stored, conflicts, warnings}");
  cmd->footer(
      "Examples:\n  swh review import L001_T01.TextGrid -s day1 --take L001_T01 -a ana --dry-run\n"
      "  swh review import L001_T01.TextGrid -s day1 --take L001_T01 -a ana\n"
      "Every change is appended with the analyst and the time; nothing is overwritten. A change\n"
      "to an item someone changed since the export is kept and listed as a conflict (exit 5).\n"
      "A file of another take, an older alignment, or edited beyond recognition is refused (5).");
  cmd->callback([args, &options] {
    auto [store, take] = open_take(
        *args, args->dry_run ? store::Store::Mode::read_only : store::Store::Mode::read_write);
    store::Catalog& catalog = store.catalog();
    const review::TakeAnalysis analysis = review::analyse_take(store, take);
    // An ELAN document is XML; anything else is read as a TextGrid.
    const std::string bytes = read_file(args->file);
    const bool eaf = bytes.find("<ANNOTATION_DOCUMENT") != std::string::npos;
    std::vector<std::string> warnings;
    const std::vector<review::PlannedChange> plan =
        eaf ? review::eaf_changes(catalog, analysis, args->session, bytes, args->file, &warnings)
            : review::textgrid_changes(catalog, analysis, args->session, bytes, args->file,
                                       &warnings);
    review::AppliedChanges done;
    if (!args->dry_run && !plan.empty()) {
      done = review::apply_changes(catalog, take, plan, args->analyst,
                                   review::import_source(eaf ? "eaf" : "textgrid", args->file));
      if (done.conflicts) options.exit_code = exit_code_for(Errc::conflict);
    }
    if (options.json) {
      nlohmann::json changes = nlohmann::json::array();
      for (const review::PlannedChange& c : plan) changes.push_back(review::describe(c));
      print_json({{"take", take.name},
                  {"changes", changes},
                  {"stored", !args->dry_run},
                  {"conflicts", done.conflicts},
                  {"warnings", warnings}});
      return;
    }
    for (const std::string& w : warnings)
      std::fprintf(stderr, "%s: warning: %s\n", args->file.c_str(), w.c_str());
    for (const review::PlannedChange& c : plan) std::printf("%s\n", review::describe(c).c_str());
    if (args->dry_run) {
      std::printf("%zu changes; nothing stored (--dry-run)\n", plan.size());
    } else {
      std::printf("%zu changes stored for %s by %s%s\n", done.changes, take.name.c_str(),
                  args->analyst.c_str(),
                  done.conflicts ? (", " + std::to_string(done.conflicts) +
                                    " in conflict with changes made since the export")
                                       .c_str()
                                 : "");
    }
  });
}

void add_review_status(CLI::App* review, GlobalOptions& options) {
  struct Args {
    std::string session, store;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = review->add_subcommand("status", "How far a session's review has come");
  cmd->add_option("--session,-s", args->session, "the session")->required();
  add_store_option(cmd, args->store);
  cmd->add_flag("--json", options.json, "print {takes[...], analysts{}}");
  cmd->footer("Example:\n  swh review status -s day1");
  cmd->callback([args, &options] {
    store::Store store = open_store(args->store, store::Store::Mode::read_only);
    const review::SessionReview r = review::review_status(store, args->session);
    if (options.json) {
      nlohmann::json out = r;
      out["session"] = args->session;
      print_json(out);
      return;
    }
    std::size_t done = 0;
    for (const review::TakeReview& t : r.takes) {
      done += t.done();
      if (!t.proposed) {
        std::printf("%s  not proposed yet (swh propose)\n", t.take.c_str());
        continue;
      }
      std::printf("%s  accents %zu/%zu phrases  classes %zu/%zu  decided %zu/%zu proposals%s\n",
                  t.take.c_str(), t.phrases_with_accent, t.phrases, t.phrases_classified, t.phrases,
                  t.decided, t.proposals, t.done() ? "  DONE" : "");
      for (const std::string& c : t.conflicts) std::printf("    CONFLICT %s\n", c.c_str());
    }
    std::printf("%zu of %zu takes reviewed\n", done, r.takes.size());
    for (const auto& [analyst, changes] : r.analysts)
      std::printf("  %s: %zu changes\n", analyst.c_str(), changes);
  });
}

void add_review_agreement(CLI::App* review, GlobalOptions& options) {
  struct Args {
    std::string session, store;
    std::vector<std::string> analysts;
    double tolerance_ms = 50;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = review->add_subcommand(
      "agreement", "How far two analysts agree: accents and strokes within a tolerance, classes");
  cmd->add_option("--session,-s", args->session, "the session")->required();
  cmd->add_option("--analysts", args->analysts, "the two analysts, as they named themselves")
      ->required()
      ->delimiter(',')
      ->expected(2);
  cmd->add_option("--tolerance-ms", args->tolerance_ms,
                  "how far apart two analysts' points may be and still agree")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  add_store_option(cmd, args->store);
  cmd->add_flag("--json", options.json,
                "print {analysts, tolerance_ms, accents{phrases, agreed, share}, strokes{...}, "
                "classes{phrases, agreed, kappa}, disagreements[{take, phrase, tier, first, "
                "second}]}");
  cmd->footer(
      "Example:\n  swh review agreement -s day1 --analysts ana,ben\n"
      "Each analyst's own decisions (the latest change each made to an item), phrase by phrase:\n"
      "a tier agrees in a phrase both decided when they placed the same points, each within the\n"
      "tolerance of the other's; gesture classes by Cohen's kappa. The phrases they differ on\n"
      "are listed for a third look. Exit code 0; 2 the same analyst twice; 3 no such session.");
  cmd->callback([args, &options] {
    store::Store store = open_store(args->store, store::Store::Mode::read_only);
    if (args->analysts[0] == args->analysts[1])
      throw CLI::ValidationError("--analysts", "name two different analysts");
    const review::Agreement a = review::review_agreement(
        store, args->session, args->analysts[0], args->analysts[1], args->tolerance_ms / 1000);
    if (options.json) {
      nlohmann::json out = a;
      out["session"] = args->session;
      print_json(out);
      return;
    }
    std::printf("%s and %s, within %.0f ms:\n", a.first.c_str(), a.second.c_str(),
                args->tolerance_ms);
    std::printf("  pitch accents  %zu of %zu phrases agree (%.0f%%)\n", a.accents.agreed,
                a.accents.phrases, 100 * a.accents.share());
    std::printf("  strokes        %zu of %zu phrases agree (%.0f%%)\n", a.strokes.agreed,
                a.strokes.phrases, 100 * a.strokes.share());
    std::printf("  gesture class  %zu of %zu phrases agree, Cohen's kappa %.2f\n", a.classes.agreed,
                a.classes.phrases, a.classes.kappa);
    for (const review::Disagreement& d : a.disagreements) {
      std::string first, second;
      for (const std::string& x : d.first) first += (first.empty() ? "" : ", ") + x;
      for (const std::string& x : d.second) second += (second.empty() ? "" : ", ") + x;
      std::printf("  %s phrase %d %s: %s: %s; %s: %s\n", d.take.c_str(), d.phrase, d.tier.c_str(),
                  a.first.c_str(), first.empty() ? "none" : first.c_str(), a.second.c_str(),
                  second.empty() ? "none" : second.c_str());
    }
  });
}

void add_review_auto_confirm(CLI::App* review, GlobalOptions& options) {
  struct Args {
    std::string session, store, simulated;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = review->add_subcommand(
      "auto-confirm", "Confirm the best proposals automatically, as a demo stand-in for analysts");
  cmd->add_option("--session,-s", args->session, "the session")->required();
  cmd->add_option("--classes-from", args->simulated,
                  "the folder `swh simulate` wrote: each phrase's gesture class from its truth");
  add_store_option(cmd, args->store);
  cmd->add_flag("--json", options.json, "print {analyst, takes, accents, strokes, ...}");
  cmd->footer(
      "Example:\n  swh review auto-confirm -s day1 --classes-from /tmp/sim\n"
      "For demos and tests, not for shipping characters: per phrase the best-ranked accent and\n"
      "stroke (with its phases) and every transition are confirmed under the analyst name\n"
      "\"" +
      std::string(simulate::kDemoAnalyst) +
      "\", so they are never mistaken for a person's.\n"
      "What a person already decided is left alone. Exit code 0; 3 no such session or truth.");
  cmd->callback([args, &options] {
    store::Store store = open_store(args->store, store::Store::Mode::read_write);
    const simulate::AutomaticReview r =
        simulate::confirm_automatically(store, args->session, args->simulated);
    if (options.json) {
      print_json({{"analyst", simulate::kDemoAnalyst},
                  {"takes", r.takes},
                  {"accents", r.accents},
                  {"strokes", r.strokes},
                  {"phases", r.phases},
                  {"transitions", r.transitions},
                  {"classes", r.classes}});
      return;
    }
    std::printf(
        "%s confirmed in %zu takes: %zu accents, %zu strokes, %zu phases, %zu transitions; "
        "classified %zu gestures\n",
        simulate::kDemoAnalyst, r.takes, r.accents, r.strokes, r.phases, r.transitions, r.classes);
  });
}

void add_score_command(CLI::App& app, GlobalOptions& options) {
  struct Args {
    std::string session, store, simulated;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "score", "Score a simulated session's sync, alignment and proposals against its truth");
  cmd->add_option("--session,-s", args->session, "the session")->required();
  cmd->add_option("--truth", args->simulated, "the folder `swh simulate` wrote for it")->required();
  add_store_option(cmd, args->store);
  cmd->add_flag("--json", options.json,
                "print {takes, sync{KIND{median_s, p95_s, worst_s, n}}, words, ...}");
  cmd->footer(
      "Example:\n  swh score -s demo --truth /tmp/sim\n"
      "Per stage the errors' median, 95th percentile and worst: each stream's sync offset against\n"
      "where the simulator put it, each aligned word's start and end against the words spoken,\n"
      "the best pitch-accent proposal of each phrase against its accent, the nearest stroke\n"
      "proposal against each gesture's stroke peak. Exit code 0; 3 no such session or truth\n"
      "folder.");
  cmd->callback([args, &options] {
    store::Store store = open_store(args->store, store::Store::Mode::read_only);
    const simulate::SessionScore s = simulate::score_session(store, args->session, args->simulated);
    const auto spread = [](const simulate::ErrorSpread& e) {
      return nlohmann::json{{"n", e.errors_s.size()},
                            {"median_s", e.median_s()},
                            {"p95_s", e.percentile_s(0.95)},
                            {"worst_s", e.worst_s()}};
    };
    simulate::ErrorSpread accents, strokes;
    accents.errors_s = s.proposals.accent_errors_s;
    strokes.errors_s = s.proposals.stroke_errors_s;
    if (options.json) {
      nlohmann::json sync = nlohmann::json::object();
      for (const auto& [kind, e] : s.sync) sync[kind] = spread(e);
      print_json({{"takes", s.takes},
                  {"takes_without_truth", s.takes_without_truth},
                  {"sync", sync},
                  {"words", s.words},
                  {"words_aligned", s.words_aligned},
                  {"word_boundaries", spread(s.word_boundaries)},
                  {"accents", spread(accents)},
                  {"accents_within_50ms", s.proposals.accents_met},
                  {"phrases", s.proposals.phrases},
                  {"strokes", spread(strokes)},
                  {"strokes_within_50ms", s.proposals.strokes_met},
                  {"gestures", s.proposals.gestures},
                  {"phase_boundaries", s.proposals.phase_boundaries},
                  {"phase_boundaries_within_100ms", s.proposals.phase_boundaries_met}});
      return;
    }
    std::printf("%zu takes scored against the simulator's truth%s\n", s.takes,
                s.takes_without_truth ? " (some had no truth)" : "");
    std::printf("%-22s %-34s %9s %9s %9s\n", "stage", "measured", "median", "p95", "worst");
    const auto row = [](const std::string& stage, const std::string& what,
                        const simulate::ErrorSpread& e) {
      std::printf("%-22s %-34s %6.1f ms %6.1f ms %6.1f ms\n", stage.c_str(), what.c_str(),
                  1000 * e.median_s(), 1000 * e.percentile_s(0.95), 1000 * e.worst_s());
    };
    for (const auto& [kind, e] : s.sync)
      row("sync: " + kind, std::to_string(e.errors_s.size()) + " streams' offsets", e);
    row("word boundaries",
        std::to_string(s.words_aligned) + " of " + std::to_string(s.words) + " words",
        s.word_boundaries);
    row("pitch-accent proposals",
        std::to_string(s.proposals.accents_met) + " of " + std::to_string(s.proposals.phrases) +
            " phrases within 50 ms",
        accents);
    row("stroke proposals",
        std::to_string(s.proposals.strokes_met) + " of " + std::to_string(s.proposals.gestures) +
            " gestures within 50 ms",
        strokes);
    std::printf("%-22s %zu of %zu within 100 ms\n", "gesture phases",
                s.proposals.phase_boundaries_met, s.proposals.phase_boundaries);
  });
}

}  // namespace

void add_review_commands(CLI::App& app, GlobalOptions& options) {
  add_score_command(app, options);
  add_propose_command(app, options);
  add_plot_command(app, options);
  CLI::App* review =
      app.add_subcommand("review", "Analysts' review: export a take, import the edits, status");
  review->require_subcommand(1);
  add_review_export(review, options);
  add_review_import(review, options);
  add_review_status(review, options);
  add_review_agreement(review, options);
  add_review_auto_confirm(review, options);
}

}  // namespace swh::cli
