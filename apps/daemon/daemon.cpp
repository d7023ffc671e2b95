#include "apps/daemon/daemon.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include <spdlog/sinks/ansicolor_sink.h>
#include <spdlog/sinks/rotating_file_sink.h>
#include <spdlog/sinks/systemd_sink.h>

#include "core/file.hpp"
#include "swh/error.hpp"

namespace swh::daemon {
namespace {

// Under systemd, stderr already goes to the journal: log there natively instead, with levels.
bool under_journal() {
  return std::getenv("JOURNAL_STREAM") != nullptr ||
         std::filesystem::exists("/run/systemd/journal/socket");
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& daemon, const std::string& file,
                                            const std::string& session) {
  std::vector<spdlog::sink_ptr> sinks;
  try {
    sinks.push_back(
        std::make_shared<spdlog::sinks::rotating_file_sink_mt>(file, 64 * 1024 * 1024, 5));
  } catch (const spdlog::spdlog_ex& e) {
    throw Error(Errc::io_error, std::string("cannot open the log: ") + e.what(),
                ErrorPosition::of(file), "give a --log in a writable folder");
  }
  if (under_journal()) {
    sinks.push_back(std::make_shared<spdlog::sinks::systemd_sink_mt>(daemon));
  } else {
    sinks.push_back(std::make_shared<spdlog::sinks::ansicolor_stderr_sink_mt>());
  }
  auto logger = std::make_shared<spdlog::logger>(daemon, sinks.begin(), sinks.end());
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e%z %l [" + session + "] %v");
  logger->flush_on(spdlog::level::info);
  return logger;
}

// "swh-ingestd" -> "ingestd": the stem of its files in STORE/logs.
std::string stem_of(const std::string& daemon) {
  return daemon.starts_with("swh-") ? daemon.substr(4) : daemon;
}

}  // namespace

void Daemon::add_options(CLI::App& app) {
  app.add_option("--session,-s", session, "the session")->required();
  app.add_option("--store", store_flag,
                 "the session store (else SWH_STORE, the config file, ~/.local/share/swh/store)");
  app.add_option("--log", log_file,
                 "log file (default STORE/logs/" + stem_of(name) + "-SESSION.log)");
}

int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is 0
  }
  return -1;
}

int Daemon::run(const std::function<int(store::Store&, spdlog::logger&)>& body) const {
  try {
    store::StoreLocation location = store::resolve_store_location(
        store_flag.empty() ? std::nullopt : std::optional(store_flag));
    store::Store store = store::Store::open(location.root, store::Store::Mode::read_write);
    make_folder(store.root() + "/logs");
    const std::string stem = store.root() + "/logs/" + stem_of(name) + "-" + session;
    const int lock = ::open((stem + ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock < 0 || ::flock(lock, LOCK_EX | LOCK_NB) != 0) {
      std::cerr << name << ": error: another " << name << " already runs for session " << session
                << " (lock " << stem << ".lock) (stop it first, or give another session)\n";
      return 5;
    }
    const auto logger = make_logger(name, log_file.empty() ? stem + ".log" : log_file, session);
    return body(store, *logger);
  } catch (const Error& e) {
    std::cerr << name << ": error: " << e.what() << "\n";
    switch (e.code()) {
      case Errc::not_found:
        return 3;
      case Errc::io_error:
        return 4;
      case Errc::conflict:
        return 5;
      default:
        return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << name << ": internal error: " << e.what() << " (a bug in swh; please report it)\n";
    return 70;
  }
}

}  // namespace swh::daemon
