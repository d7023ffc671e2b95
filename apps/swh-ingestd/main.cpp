// swh-ingestd: the ingest daemon of one capture session. Watches the session's drop folder and
// ingests every take as it completes (ingest/drop_folder.hpp); logs to a file and to the
// systemd journal; one instance per session, by a lock in the store.
#include <fcntl.h>
#include <sys/file.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>

#include <spdlog/sinks/ansicolor_sink.h>
#include <spdlog/sinks/rotating_file_sink.h>
#include <spdlog/sinks/systemd_sink.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "align/session_alignment.hpp"
#include "core/file.hpp"
#include "ingest/drop_folder.hpp"
#include "store/session.hpp"
#include "store/store.hpp"
#include "swh/error.hpp"

namespace {

std::atomic<bool> stop_requested{false};

// Under systemd, stderr already goes to the journal: log there natively instead, with levels.
bool under_journal() {
  return std::getenv("JOURNAL_STREAM") != nullptr ||
         std::filesystem::exists("/run/systemd/journal/socket");
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& file, const std::string& session) {
  std::vector<spdlog::sink_ptr> sinks;
  try {
    sinks.push_back(
        std::make_shared<spdlog::sinks::rotating_file_sink_mt>(file, 64 * 1024 * 1024, 5));
  } catch (const spdlog::spdlog_ex& e) {
    throw swh::Error(swh::Errc::io_error, std::string("cannot open the log: ") + e.what(),
                     swh::ErrorPosition::of(file), "give a --log in a writable folder");
  }
  if (under_journal()) {
    sinks.push_back(std::make_shared<spdlog::sinks::systemd_sink_mt>("swh-ingestd"));
  } else {
    sinks.push_back(std::make_shared<spdlog::sinks::ansicolor_stderr_sink_mt>());
  }
  auto logger = std::make_shared<spdlog::logger>("swh-ingestd", sinks.begin(), sinks.end());
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e%z %l [" + session + "] %v");
  logger->flush_on(spdlog::level::info);
  return logger;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swh-ingestd watches a capture session's drop folder and ingests every take into the session "
      "store as "
      "soon as its files are complete, once only, surviving restarts.",
      "swh-ingestd"};
  std::string session, store_flag, folder, log_file;
  double settle = 2, rescan = 5, tolerance = 1, short_grace = 60;
  app.add_option("--session,-s", session, "the session whose drop folder is watched")->required();
  app.add_option("--store", store_flag,
                 "the session store (else SWH_STORE, the config file, ~/.local/share/swh/store)");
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
  app.add_option("--log", log_file, "log file (default STORE/logs/ingestd-SESSION.log)");
  app.footer(
      "Example:\n  swh-ingestd --session day1 --store /srv/swh\n"
      "Systemd: apps/swh-ingestd/swh-ingestd@.service (systemctl start swh-ingestd@day1).\n"
      "Stops on SIGTERM or SIGINT after the take in hand. Exit codes: 0 stopped, 3 no such "
      "session,\n"
      "4 I/O, 5 another swh-ingestd already watches the session, 2 usage.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is 0; CLI11's own codes are not swh's
  }

  try {
    swh::store::StoreLocation location = swh::store::resolve_store_location(
        store_flag.empty() ? std::nullopt : std::optional(store_flag));
    swh::store::Store store =
        swh::store::Store::open(location.root, swh::store::Store::Mode::read_write);
    swh::make_folder(store.root() + "/logs");
    const std::string lock_path = store.root() + "/logs/ingestd-" + session + ".lock";
    int lock = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock < 0 || ::flock(lock, LOCK_EX | LOCK_NB) != 0) {
      std::cerr << "swh-ingestd: error: another swh-ingestd already watches session " << session
                << " (lock " << lock_path << ") (stop it first, or watch another session)\n";
      return 5;
    }
    auto logger = make_logger(
        log_file.empty() ? store.root() + "/logs/ingestd-" + session + ".log" : log_file, session);
    swh::ingest::LogSink log = [logger](swh::ingest::LogLevel level, const std::string& text) {
      switch (level) {
        case swh::ingest::LogLevel::debug:
          logger->debug(text);
          break;
        case swh::ingest::LogLevel::info:
          logger->info(text);
          break;
        case swh::ingest::LogLevel::warning:
          logger->warn(text);
          break;
        case swh::ingest::LogLevel::error:
          logger->error(text);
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
        logger->warn("cannot write the status for `swh session status`: {}", e.what());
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
  } catch (const swh::Error& e) {
    std::cerr << "swh-ingestd: error: " << e.what() << "\n";
    switch (e.code()) {
      case swh::Errc::not_found:
        return 3;
      case swh::Errc::io_error:
        return 4;
      case swh::Errc::conflict:
        return 5;
      default:
        return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "swh-ingestd: internal error: " << e.what()
              << " (a bug in swh; please report it)\n";
    return 70;
  }
}
