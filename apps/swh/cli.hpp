// Shared pieces of the swh command line: how each library's commands are registered, and how
// errors become messages and exit codes (docs/cli.md lists them).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>

#include "formats/header_probe.hpp"
#include "swh/error.hpp"

namespace swh::cli {

// Options every command shares; --json switches both results and errors to JSON.
struct GlobalOptions {
  bool json = false;
  int exit_code = 0;  // a command that reports problems itself sets this (docs/cli.md)
};

// Exit codes, documented in docs/cli.md.
enum ExitCode {
  kOk = 0,
  kInvalidInput = 1,  // the input is malformed or out of range
  kUsage = 2,         // unknown option, missing argument
  kNotFound = 3,
  kIoError = 4,
  kConflict = 5,
  kUnsupported = 6,
  kRejected = 8,   // swh nightly: tonight's database is worse than the last accepted one
  kInternal = 70,  // a bug in swh (sysexits EX_SOFTWARE)
};

// The exit code of an error (docs/cli.md).
int exit_code_for(Errc code);

// swh's description, examples and --version, as both of its programs show them.
void describe_swh(CLI::App& app);
// Parses the arguments and runs the command they name; errors become messages and exit codes.
int run_swh(CLI::App& app, GlobalOptions& options, int argc, char** argv);

// Every command, as swh-commands runs them: a whole run of `swh ARGS...` in this process
// (the mutation campaign runs commands so, tests/mutation/).
int run_every_command(int argc, char** argv);

// Pretty-printed JSON on standard output.
void print_json(const nlohmann::json& value);

// Progress of long work as one self-erasing line on a terminal's standard error; silent with
// --json or when standard error is not a terminal.
std::function<void(const std::string&)> progress_line(const GlobalOptions& options);

// One registration function per library's group of commands.
void add_timecode_command(CLI::App& app, GlobalOptions& options);  // swh_core
void add_grammar_command(CLI::App& app, GlobalOptions& options);   // swh_author
// swh_formats: describes each file with `probe` (formats::probe_by_header, or probe_file with
// video).
void add_probe_command(CLI::App& app, GlobalOptions& options,
                       formats::ProbeReport (*probe)(const std::string& path));
void add_simulate_command(CLI::App& app, GlobalOptions& options);  // swh_simulate
void add_solve_command(CLI::App& app, GlobalOptions& options);     // swh_marker_solve
void add_align_command(CLI::App& app, GlobalOptions& options);     // swh_align
void add_prosody_commands(CLI::App& app, GlobalOptions& options);  // swh_prosody: pitch, gestures
void add_review_commands(CLI::App& app, GlobalOptions& options);   // swh_review: propose, plot
void add_db_commands(CLI::App& app, GlobalOptions& options);       // swh_units: db build, info
void add_synth_commands(CLI::App& app, GlobalOptions& options);    // swh_synth: plan, batch
void add_serve_command(CLI::App& app, GlobalOptions& options);     // cpp-httplib
void add_studio_command(CLI::App& app, GlobalOptions& options);    // swh_studio
void add_nightly_command(CLI::App& app, GlobalOptions& options);   // swh_nightly
void add_preview_command(CLI::App& app, GlobalOptions& options);   // swh_preview
// session, ingest, sync, take, store: the session store (swh_ingest)
void add_store_commands(CLI::App& app, GlobalOptions& options);
// capture: the session's cameras and the takes swh-captured records (swh_capture_devices)
void add_capture_commands(CLI::App& app, GlobalOptions& options);
// The cameras' lines of swh-captured's status (`swh capture status`, `swh session status`).
void print_capture_status(const nlohmann::json& status);

}  // namespace swh::cli
