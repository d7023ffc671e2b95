// Shared pieces of the swh command line: how each library's commands are registered, and how
// errors become messages and exit codes (docs/cli.md lists them).
#pragma once

#include <CLI/CLI.hpp>

namespace swh::cli {

// Options every command shares; --json switches both results and errors to JSON.
struct GlobalOptions {
  bool json = false;
};

// One registration function per library's group of commands.
void add_timecode_command(CLI::App& app, GlobalOptions& options);  // swh_core

}  // namespace swh::cli
