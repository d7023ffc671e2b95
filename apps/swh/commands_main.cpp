// swh-commands: every swh command. `swh` answers its quick commands itself and runs this
// program for the rest (apps/swh/main.cpp), so that `swh --version` loads no codec or database.
#include "apps/swh/cli.hpp"
#include "formats/probe.hpp"

int main(int argc, char** argv) {
  CLI::App app;
  swh::cli::describe_swh(app);
  swh::cli::GlobalOptions options;
  swh::cli::add_timecode_command(app, options);
  swh::cli::add_grammar_command(app, options);
  swh::cli::add_probe_command(app, options, swh::formats::probe_file);
  swh::cli::add_simulate_command(app, options);
  swh::cli::add_store_commands(app, options);
  swh::cli::add_align_command(app, options);
  swh::cli::add_prosody_commands(app, options);
  swh::cli::add_review_commands(app, options);
  swh::cli::add_db_commands(app, options);
  swh::cli::add_synth_commands(app, options);
  swh::cli::add_preview_command(app, options);
  swh::cli::add_serve_command(app, options);
  return swh::cli::run_swh(app, options, argc, argv);
}
