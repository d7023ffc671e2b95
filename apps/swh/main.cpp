// swh: the command line. A capture day's scripts call it thousands of times, so it answers the
// quick commands itself — `--version`, `timecode`, and `probe` of C3D, BVH and audio files —
// linking only core and the small codecs, and runs swh-commands, which has every command and
// every library, for all else (the same arguments, the same output and exit codes).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

#include "apps/swh/cli.hpp"
#include "formats/header_probe.hpp"
#include "swh/error.hpp"

namespace {

namespace fs = std::filesystem;

// `swh probe` with files that are all known by their first bytes: no video to open.
bool probes_without_video(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    if (argv[i][0] == '-') continue;  // --json, --help
    try {
      if (!swh::formats::recognise_by_header(argv[i])) return false;
    } catch (const swh::Error&) {
      return false;  // swh-commands reports it
    }
  }
  return true;
}

bool answered_here(int argc, char** argv) {
  if (argc < 2) return false;
  const std::string command = argv[1];
  return command == "--version" || command == "timecode" ||
         (command == "probe" && probes_without_video(argc, argv));
}

// Where swh-commands is: installed in PREFIX/libexec/swh beside PREFIX/bin/swh, or in the same
// folder (a build tree).
fs::path commands_program() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  const fs::path folder = error ? fs::path(".") : self.parent_path();
  for (const fs::path& candidate :
       {folder / "../libexec/swh/swh-commands", folder / "swh-commands"}) {
    if (fs::exists(candidate, error)) return candidate;
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  if (!answered_here(argc, argv)) {
    const fs::path program = commands_program();
    if (!program.empty()) execv(program.c_str(), argv);
    std::fprintf(stderr,
                 "swh: error: cannot run swh-commands (%s), which has every command but "
                 "--version, timecode and probe\n  hint: reinstall swh: it belongs in "
                 "PREFIX/libexec/swh/ beside PREFIX/bin/swh\n",
                 program.empty() ? "not found" : std::strerror(errno));
    return swh::cli::kInternal;
  }
  CLI::App app;
  swh::cli::describe_swh(app);
  swh::cli::GlobalOptions options;
  swh::cli::add_timecode_command(app, options);
  swh::cli::add_probe_command(app, options, swh::formats::probe_by_header);
  return swh::cli::run_swh(app, options, argc, argv);
}
