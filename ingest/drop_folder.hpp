// Watching a session's drop folder, as swh-ingestd does on capture days: the recorders deliver
// each take into the folder (a subfolder per take, or files named by line and take at its
// top), and every take is ingested as soon as it is complete — its files closed after writing
// and unchanged for a settling time — and once only. Events come from inotify; a periodic
// rescan catches what inotify cannot report (an overflowing queue, network file systems), and
// the first scan picks up whatever arrived while the daemon was down. Interrupted ingests are
// finished first.
//
//   DropFolderWatcher watcher(store, {"day1"}, log);
//   watcher.run(stop);   // until `stop` becomes true
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "ingest/take_ingest.hpp"
#include "store/store.hpp"

namespace swh::ingest {

enum class LogLevel { debug, info, warning, error };

// One line of the daemon's log, for a file and the journal.
using LogSink = std::function<void(LogLevel, const std::string&)>;

struct DropFolderOptions {
  std::string session;
  std::string folder;     // default: the session's drop folder
  double settle_s = 2.0;  // quiet time after the last change before a take counts as complete
  double rescan_s = 5.0;  // full rescans, whatever inotify says
  double tolerance_frames = 1.0;  // see SyncSettings
  // For a take whose names carry no line and take: the script line its files most likely
  // hold (swh-ingestd hands in the aligner's; swh_ingest cannot depend on swh_align). Such a
  // take is given the line's next free take number. Unset: such takes are not ingested.
  std::function<int(const std::vector<std::string>& paths)> guess_line;
  // A take with a short file (less than its header declares) is retried while a recorder may
  // still be writing it; closed and unchanged this long, it is stored as it is, with a warning.
  double short_grace_s = 60.0;
  // What the watcher is doing, as one line whenever it changes ("ingesting S01_L003_T02",
  // "idle: 42 takes ingested", "waiting: no space left on the store's disk ..."): systemd's
  // STATUS=, and the status file `swh session status` shows.
  std::function<void(const std::string&)> on_status;
  // Called several times a second while the watcher runs: the service manager's watchdog.
  std::function<void()> on_alive;
};

class DropFolderWatcher {
 public:
  // Throws swh::Error: not_found (session, or a drop folder it lacks), io_error (inotify).
  DropFolderWatcher(store::Store& store, DropFolderOptions options, LogSink log);
  ~DropFolderWatcher();
  DropFolderWatcher(const DropFolderWatcher&) = delete;
  DropFolderWatcher& operator=(const DropFolderWatcher&) = delete;

  // Finishes interrupted ingests, then watches until `stop` is set (checked several times a
  // second), ingesting each take as it completes.
  void run(const std::atomic<bool>& stop);
  // One round: reads pending events, and ingests every take that is complete now. Returns
  // what was ingested (tests drive the watcher with it).
  std::vector<IngestOutcome> poll(std::chrono::milliseconds wait = std::chrono::milliseconds(0));

  const std::string& folder() const { return folder_; }
  std::size_t takes_ingested() const { return ingested_; }

 private:
  struct Candidate {
    std::vector<std::string> paths;  // a take folder, or the files of a take at the top
    std::string signature;           // names, sizes and times of its files
    std::chrono::steady_clock::time_point changed;   // when to count its settling from
    std::chrono::steady_clock::time_point modified;  // when its files last changed
    std::string done_signature;                      // what was ingested (or found ingested)
    std::string failed_signature;  // what last failed, not retried until it changes
  };
  void watch_folder(const std::string& path);
  void read_events(std::chrono::milliseconds wait);
  void scan();
  bool take_already_ingested(const std::vector<std::string>& files);
  int next_take_number(int line);
  void status(const std::string& line);  // to on_status, when it changed
  std::string idle_status() const;

  store::Store& store_;
  DropFolderOptions options_;
  LogSink log_;
  std::string folder_;
  int inotify_ = -1;
  std::map<int, std::string> watches_;
  std::map<std::string, Candidate> candidates_;  // by take key
  std::set<std::string> open_for_writing_;       // modified and not yet closed
  std::set<std::string> unnamed_;                // top-level files already warned about
  std::chrono::steady_clock::time_point last_scan_{};
  bool dirty_ = true;
  const std::atomic<bool>* stop_ = nullptr;  // run()'s, checked between takes
  std::size_t ingested_ = 0;
  std::string last_status_;
};

}  // namespace swh::ingest
