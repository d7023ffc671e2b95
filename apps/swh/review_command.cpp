// swh propose: proposals for a session's analysts (review/session_proposals.hpp); swh plot: the
// picture of one take they would rather look at than read (review/take_plot.hpp).
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/swh/cli.hpp"
#include "ingest/session.hpp"
#include "ingest/take_ingest.hpp"
#include "review/session_proposals.hpp"
#include "review/take_plot.hpp"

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
      "with the proposer's version and score; a take an analyst has decided about is left as\n"
      "it is, even with --force. Exit code 0; 3 when the session or take is unknown.");
  cmd->callback([args, &options] {
    ingest::Store store = open_store(args->store, ingest::Store::Mode::read_write);
    review::SessionProposeOptions o;
    if (!args->take.empty()) o.take = args->take;
    o.force = args->force;
    const std::vector<review::TakeProposals> done =
        review::propose_session(store, args->session, o, progress_line(options));
    if (options.json) {
      nlohmann::json all = nlohmann::json::array();
      for (const review::TakeProposals& t : done) {
        all.push_back({{"take", t.take},
                       {"proposed", t.proposed},
                       {"skipped", t.skipped},
                       {"decided", t.decided},
                       {"phrases", t.phrases},
                       {"accents", t.accents},
                       {"strokes", t.strokes},
                       {"transitions", t.transitions},
                       {"notes", t.notes}});
      }
      print_json({{"proposer", review::kProposerVersion}, {"takes", all}});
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
    ingest::Store store = open_store(args->store, ingest::Store::Mode::read_only);
    db::Catalog& catalog = store.catalog();
    if (args->session.empty()) {
      const std::vector<db::SessionRecord> sessions = catalog.sessions();
      if (sessions.size() != 1) {
        std::string names;
        for (const db::SessionRecord& s : sessions) names += (names.empty() ? "" : ", ") + s.name;
        throw CLI::ValidationError("--session", "the store has " + std::to_string(sessions.size()) +
                                                    " sessions; name one (" + names + ")");
      }
      args->session = sessions.front().name;
    }
    const db::TakeRecord take =
        ingest::require_take(catalog, ingest::require_session(store, args->session), args->take);
    const review::TakeAnalysis analysis = review::analyse_take(store, take);
    std::vector<db::ProposalRecord> proposals;
    if (std::optional<db::ProposalRunRecord> run = catalog.latest_proposal_run(take.id)) {
      proposals = catalog.proposals(run->id);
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

}  // namespace

void add_review_commands(CLI::App& app, GlobalOptions& options) {
  add_propose_command(app, options);
  add_plot_command(app, options);
}

}  // namespace swh::cli
