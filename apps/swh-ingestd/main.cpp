// swh-ingestd: the ingest daemon of one capture session. Watches the session's drop folder and
// ingests every take as it completes (ingest/drop_folder.hpp); logs to a file and to the
// systemd journal; one instance per session, by a lock in the store.
#include <systemd/sd-daemon.h>

#include <atomic>
#include <csignal>
#include <optional>

#include <CLI/CLI.hpp>

#include "align/session_alignment.hpp"
#include "apps/daemon/daemon.hpp"
#include "ingest/drop_folder.hpp"
#include "store/session.hpp"
#include "store/store.hpp"
#include "swh/error.hpp"

namespace {

std::atomic<bool> stop_requested{false};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swh-ingestd watches a capture session's drop folder and ingests every take into the session "
      "store as "
      "soon as its files are complete, once only, surviving restarts.",
      "swh-ingestd"};
  swh::daemon::Daemon daemon("swh-ingestd");
  std::string folder;
  double settle = 2, rescan = 5, tolerance = 1, short_grace = 60;
  daemon.add_options(app);
  app.add_option(
      "--folder", folder,
      "the drop folder (default: the session's, from `swh session create --drop-folder`)");
  app.add_option("--settle", settle,
                 "seconds a take's files must stay unchanged, after closing, before ingest")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--rescan", rescan, "seconds between full rescans of the folder")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--short-grace", short_grace,
                 "seconds a take with a short file (less than its header declares) must stay "
                 "closed and unchanged before it is stored as it is, with a warning")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--tolerance-frames", tolerance, "sync disagreement tolerance, in timecode frames")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.footer(
      "Example:\n  swh-ingestd --session day1 --store /srv/swh\n"
      "Systemd: apps/swh-ingestd/swh-ingestd@.service (systemctl start swh-ingestd@day1).\n"
      "Stops on SIGTERM or SIGINT after the take in hand. Exit codes: 0 stopped, 3 no such "
      "session,\n"
      "4 I/O, 5 another swh-ingestd already watches the session, 2 usage.");
  if (const int parsed = swh::daemon::parse_command_line(app, argc, argv); parsed >= 0)
    return parsed;

  return daemon.run([&](swh::store::Store& store, spdlog::logger& logger) {
    const std::string& session = daemon.session;
    swh::ingest::LogSink log = [&logger](swh::ingest::LogLevel level, const std::string& text) {
      switch (level) {
        case swh::ingest::LogLevel::debug:
          logger.debug(text);
          break;
        case swh::ingest::LogLevel::info:
          logger.info(text);
          break;
        case swh::ingest::LogLevel::warning:
          logger.warn(text);
          break;
        case swh::ingest::LogLevel::error:
          logger.error(text);
          break;
      }
    };
    swh::ingest::DropFolderOptions watch;
    watch.session = session;
    watch.folder = folder;
    watch.settle_s = settle;
    watch.rescan_s = rescan;
    watch.tolerance_frames = tolerance;
    watch.short_grace_s = short_grace;
    watch.on_status = [&](const std::string& status) {
      sd_notify(0, ("STATUS=" + status).c_str());
      try {
        swh::store::write_daemon_status(store, session, status);
      } catch (const swh::Error& e) {
        // A full disk, most likely: the journal and the log still say what the daemon does.
        logger.warn("cannot write the status for `swh session status`: {}", e.what());
      }
    };
    // WATCHDOG=1 whenever the loop comes round; systemd restarts a daemon that stops doing so.
    if (sd_watchdog_enabled(0, nullptr) > 0) watch.on_alive = [] { sd_notify(0, "WATCHDOG=1"); };
    // Takes whose names carry no line are heard: the aligner is loaded on first need.
    std::optional<swh::align::Aligner> aligner;
    watch.guess_line = [&](const std::vector<std::string>& paths) {
      if (!aligner) aligner.emplace();
      return swh::align::guess_line(store, *aligner, session, paths).line;
    };
    swh::ingest::DropFolderWatcher watcher(store, watch, log);
    std::signal(SIGTERM, [](int) { stop_requested = true; });
    std::signal(SIGINT, [](int) { stop_requested = true; });
    sd_notify(0, "READY=1");
    watcher.run(stop_requested);
    sd_notify(0, "STOPPING=1");
    watch.on_status("stopped: " + std::to_string(watcher.takes_ingested()) + " takes ingested");
    return 0;
  });
}
