// `swh simulate`: a capture session of a grammar's script, with ground truth.
#include <cstdio>
#include <iostream>

#include <unistd.h>

#include "apps/swh/cli.hpp"
#include "core/frame_rate.hpp"
#include "simulate/session.hpp"

namespace swh::cli {

void add_simulate_command(CLI::App& app, GlobalOptions& options) {
  struct Args {
    simulate::SimulateOptions session;
    std::string rate = "25";
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Simulate a capture session of a grammar's script, with ground truth");
  cmd->add_option("--grammar,-g", args->session.grammar,
                  "the .grammar file whose script is performed")
      ->required();
  cmd->add_option("--out,-o", args->session.out, "the session folder to write")->required();
  cmd->add_option("--renditions,-k", args->session.renditions, "takes of every phrase")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  cmd->add_option("--seed", args->session.seed, "the same seed gives the same session")
      ->capture_default_str();
  cmd->add_option("--rate", args->rate,
                  "the session's timecode rate: 24, 25, 29.97df, 29.97ndf, 30")
      ->capture_default_str();
  cmd->add_option("--start", args->session.start, "timecode of the first take")
      ->capture_default_str();
  cmd->add_flag(
      "--realtime", args->session.realtime,
      "deliver each take into its folder at capture pace, its files growing as they are written");
  cmd->add_option("--speed", args->session.speed, "with --realtime: this many times capture pace")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--hours", args->session.hours,
                  "repeat the script until the session holds this many hours (load tests)")
      ->check(CLI::NonNegativeNumber);
  auto days = std::make_shared<double>(0);
  cmd->add_option("--days", *days, "the same in days")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", options.json, "print the takes as JSON");
  cmd->footer(
      "Examples:\n  swh simulate --grammar fixtures/grammars/tutor.grammar --out /tmp/s\n"
      "  swh simulate -g tutor.grammar -o /srv/drop --realtime      # for the ingest daemon\n"
      "  swh simulate -g kitchen.grammar -o /tmp/load --hours 2     # a long session\n"
      "Writes one folder per take (S01_L<line>_T<take>/) with the audio recorder's\n"
      "Broadcast WAV (speech on channel 1, LTC on channel 2), the performer's BVH\n"
      "motion, its C3D markers, the camcorder's MOV and truth.json, and\n"
      "session.json. Everything in it is synthetic (docs/simulator.md).");
  cmd->callback([args, days, &options] {
    args->session.rate = FrameRate::parse(args->rate);
    if (*days > 0) args->session.hours = 24 * *days;
    simulate::SimulatedSession session =
        simulate::simulate_session(args->session, [&](int done, int total) {
          if (!options.json)
            std::cerr << "\rsimulate: take " << done << " of " << total << std::flush;
        });
    if (!options.json) std::cerr << "\n";
    nlohmann::json takes = nlohmann::json::array();
    for (const simulate::SimulatedTake& t : session.takes) {
      takes.push_back({{"take", t.folder},
                       {"line", t.line},
                       {"take_number", t.take},
                       {"audio", t.audio},
                       {"start", t.start.to_string()},
                       {"duration_s", t.duration_s}});
    }
    if (options.json) {
      print_json({{"manifest", session.manifest}, {"takes", takes}});
      return;
    }
    for (const simulate::SimulatedTake& t : session.takes) {
      std::printf("%s  line %d take %d  starts %s  %.2f s\n", t.folder.c_str(), t.line, t.take,
                  t.start.to_string().c_str(), t.duration_s);
    }
    std::cout << "wrote " << session.takes.size() << " takes and " << session.manifest << "\n";
  });
}

}  // namespace swh::cli
