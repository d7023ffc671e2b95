// What swh's daemons (swh-ingestd, swh-captured) share: the command line's parse with swh's
// exit codes, the store they run on, one instance per session by a lock in the store, a log to a
// file and to the journal (or the terminal), and errors as messages and exit codes.
#pragma once

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>

#include "store/store.hpp"

namespace swh::daemon {

// Exit codes: 0 stopped by SIGTERM/SIGINT, 2 usage, 3 no such session, 4 I/O, 5 another
// instance for the session, 1 other input errors, 70 a bug.
struct Daemon {
  explicit Daemon(std::string daemon_name) : name(std::move(daemon_name)) {}

  std::string name;  // "swh-ingestd"
  std::string session, store_flag, log_file;

  // --session, --store and --log on the command line.
  void add_options(CLI::App& app);
  // Runs `body` on the opened store with the session's lock held and the logger made; turns
  // what it throws into a message and an exit code.
  int run(const std::function<int(store::Store&, spdlog::logger&)>& body) const;
};

// Parses the command line; a usage error is exit 2 (CLI11's own codes are not swh's). Returns
// -1 when the daemon is to run.
int parse_command_line(CLI::App& app, int argc, char** argv);

}  // namespace swh::daemon
