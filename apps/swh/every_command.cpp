// Every swh command on one command line: what swh-commands runs.
#include "apps/swh/cli.hpp"
#include "formats/probe.hpp"

int swh::cli::run_every_command(int argc, char** argv) {
  CLI::App app;
  describe_swh(app);
  GlobalOptions options;
  add_timecode_command(app, options);
  add_grammar_command(app, options);
  add_probe_command(app, options, formats::probe_file);
  add_simulate_command(app, options);
  add_solve_command(app, options);
  add_store_commands(app, options);
  add_capture_commands(app, options);
  add_align_command(app, options);
  add_prosody_commands(app, options);
  add_review_commands(app, options);
  add_db_commands(app, options);
  add_synth_commands(app, options);
  add_preview_command(app, options);
  add_serve_command(app, options);
  add_studio_command(app, options);
  add_nightly_command(app, options);
  return run_swh(app, options, argc, argv);
}
