// inotify, settling and once-only ingest of a drop folder's takes.
#include "ingest/drop_folder.hpp"

#include <poll.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "store/session.hpp"
#include "swh/error.hpp"

namespace swh::ingest {
namespace fs = std::filesystem;
namespace {

constexpr std::uint32_t kEvents =
    IN_CREATE | IN_MOVED_TO | IN_MODIFY | IN_CLOSE_WRITE | IN_DELETE | IN_MOVED_FROM;

std::string file_signature(const fs::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return file.filename().string() + ":gone;";
  return file.filename().string() + ":" + std::to_string(st.st_size) + ":" +
         std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec) + ";";
}

bool hidden(const fs::path& path) {
  return path.filename().string().starts_with(".");
}

std::string fixed(double value, int digits) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

std::string summary(const IngestOutcome& o) {
  double worst = 1;
  for (const IngestedStream& s : o.streams) worst = std::min(worst, s.placement.confidence);
  return o.take_name + " v" + std::to_string(o.version) + " " +
         std::string(kTakeChangeNames[o.change]) + ": " + std::to_string(o.streams.size()) +
         " streams, " +
         (o.flagged ? std::string("sync FLAGGED")
                    : "sync ok (worst confidence " + fixed(worst, 2) + ")");
}

}  // namespace

DropFolderWatcher::DropFolderWatcher(store::Store& store, DropFolderOptions options, LogSink log)
    : store_(store), options_(std::move(options)), log_(std::move(log)) {
  const store::SessionRecord session = store::require_session(store_, options_.session);
  folder_ = options_.folder.empty() ? session.drop_folder : options_.folder;
  if (folder_.empty()) {
    throw Error(Errc::not_found, "session " + options_.session + " has no drop folder", {},
                "pass --folder, or create the session with --drop-folder");
  }
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (!fs::is_directory(folder_)) {
    ErrorPosition where;
    where.source = folder_;
    throw Error(Errc::io_error, "cannot use the drop folder: " + ec.message(), where,
                "check that it exists and is readable");
  }
  folder_ = fs::absolute(folder_).lexically_normal().string();
  inotify_ = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (inotify_ < 0) {
    throw Error(Errc::io_error,
                std::string("cannot watch for new files: inotify: ") + std::strerror(errno), {},
                "raise fs.inotify.max_user_instances, or stop other watchers");
  }
  watch_folder(folder_);
}

DropFolderWatcher::~DropFolderWatcher() {
  if (inotify_ >= 0) ::close(inotify_);
}

void DropFolderWatcher::watch_folder(const std::string& path) {
  for (const auto& [wd, watched] : watches_)
    if (watched == path) return;
  int wd = ::inotify_add_watch(inotify_, path.c_str(), kEvents);
  if (wd < 0) {
    // Without a watch the periodic rescan still finds the take, only later.
    log_(LogLevel::warning,
         "cannot watch " + path + " (" + std::strerror(errno) + "): found by rescans only");
    return;
  }
  watches_[wd] = path;
}

void DropFolderWatcher::read_events(std::chrono::milliseconds wait) {
  pollfd ready{inotify_, POLLIN, 0};
  if (::poll(&ready, 1, static_cast<int>(wait.count())) <= 0) return;
  alignas(inotify_event) char buffer[16384];
  for (;;) {
    ssize_t got = ::read(inotify_, buffer, sizeof buffer);
    if (got <= 0) break;
    for (char* at = buffer; at < buffer + got;) {
      const auto* event = reinterpret_cast<const inotify_event*>(at);
      at += sizeof(inotify_event) + event->len;
      dirty_ = true;
      if (event->mask & IN_Q_OVERFLOW) continue;  // the rescan that follows sees everything
      auto watched = watches_.find(event->wd);
      if (watched == watches_.end() || event->len == 0) continue;
      fs::path path = fs::path(watched->second) / event->name;
      if ((event->mask & (IN_CREATE | IN_MOVED_TO)) && (event->mask & IN_ISDIR) && !hidden(path))
        watch_folder(path.string());
      if (event->mask & IN_MODIFY) open_for_writing_.insert(path.string());
      if (event->mask & (IN_CLOSE_WRITE | IN_DELETE | IN_MOVED_FROM))
        open_for_writing_.erase(path.string());
    }
  }
}

void DropFolderWatcher::scan() {
  const auto now = std::chrono::steady_clock::now();
  last_scan_ = now;
  dirty_ = false;
  std::map<std::string, std::pair<std::vector<std::string>, std::string>>
      found;  // key → paths, signature
  std::error_code ec;
  std::vector<fs::path> entries;
  for (const auto& entry : fs::directory_iterator(folder_, ec)) entries.push_back(entry.path());
  std::sort(entries.begin(), entries.end());
  for (const fs::path& entry : entries) {
    if (hidden(entry)) continue;
    if (fs::is_directory(entry, ec)) {
      watch_folder(entry.string());
      std::vector<fs::path> files;
      for (const auto& inside : fs::directory_iterator(entry, ec))
        if (!hidden(inside.path()) && inside.is_regular_file(ec)) files.push_back(inside.path());
      if (files.empty()) continue;
      std::sort(files.begin(), files.end());
      std::string signature;
      for (const fs::path& f : files) signature += file_signature(f);
      found[entry.string()] = {{entry.string()}, signature};
    } else if (fs::is_regular_file(entry, ec) && formats::has_media_extension(entry.string())) {
      // Recorders that deliver flat: the files of a take share its line and take in their names.
      std::optional<std::pair<int, int>> take =
          store::line_and_take_from_name(entry.stem().string());
      if (!take) {
        if (unnamed_.insert(entry.string()).second)
          log_(LogLevel::warning, entry.string() +
                                      ": its name does not say its line and take (like "
                                      "S01_L003_T02.wav): not ingested");
        continue;
      }
      auto& [paths, signature] =
          found[folder_ + "/L" + std::to_string(take->first) + "_T" + std::to_string(take->second)];
      paths.push_back(entry.string());
      signature += file_signature(entry);
    }
  }
  for (auto it = candidates_.begin(); it != candidates_.end();) {
    if (!found.count(it->first)) {
      it = candidates_.erase(it);
    } else {
      ++it;
    }
  }
  for (auto& [key, take] : found) {
    Candidate& c = candidates_[key];
    if (c.signature != take.second) {
      c.signature = take.second;
      c.changed = c.modified = now;
    }
    c.paths = take.first;
  }
}

int DropFolderWatcher::next_take_number(int line) {
  const store::SessionRecord session = store::require_session(store_, options_.session);
  int highest = 0;
  for (const store::TakeRecord& t : store_.catalog().takes().all(session.id))
    if (t.line == line) highest = std::max(highest, t.take);
  return highest + 1;
}

bool DropFolderWatcher::take_already_ingested(const std::vector<std::string>& paths) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const std::string& p : paths) {
    if (fs::is_directory(p, ec)) {
      for (const auto& inside : fs::directory_iterator(p, ec))
        if (!hidden(inside.path()) && inside.is_regular_file(ec) &&
            formats::has_media_extension(inside.path().string()))
          files.push_back(inside.path());
    } else {
      files.push_back(p);
    }
  }
  if (files.empty()) return true;  // nothing that looks like media (yet)
  return std::all_of(files.begin(), files.end(), [&](const fs::path& f) {
    return ingest::already_ingested(store_, f.string());
  });
}

std::vector<IngestOutcome> DropFolderWatcher::poll(std::chrono::milliseconds wait) {
  read_events(wait);
  const auto now = std::chrono::steady_clock::now();
  if (dirty_ || now - last_scan_ >= std::chrono::duration<double>(options_.rescan_s)) scan();
  std::vector<IngestOutcome> done;
  bool attempted = false, waiting = false;
  const auto settle = std::chrono::duration<double>(options_.settle_s);
  for (auto& [key, c] : candidates_) {
    if (c.signature == c.done_signature || c.signature == c.failed_signature) continue;
    if (now - c.changed < settle) continue;
    // Named, not captured: clang 14 (the fuzz build) cannot capture structured bindings.
    const std::string folder = key + "/";
    const std::vector<std::string>& paths = c.paths;
    bool writing =
        std::any_of(open_for_writing_.begin(), open_for_writing_.end(), [&](const std::string& f) {
          return f.starts_with(folder) || std::find(paths.begin(), paths.end(), f) != paths.end();
        });
    if (writing) continue;  // a recorder still holds a file open
    if (take_already_ingested(c.paths)) {
      c.done_signature = c.signature;
      continue;
    }
    attempted = true;
    const std::string take = fs::path(key).filename().string();
    status("ingesting " + take);
    IngestRequest request;
    request.session = options_.session;
    request.paths = c.paths;
    request.operator_name = "swh-ingestd";
    request.tolerance_frames = options_.tolerance_frames;
    request.accept_short =
        now - c.modified >= std::chrono::duration<double>(options_.short_grace_s);
    try {
      bool named = false;
      for (const std::string& p : c.paths)
        named = named || store::line_and_take_from_name(fs::path(p).stem().string()).has_value();
      if (!named && options_.guess_line) {
        request.line = options_.guess_line(c.paths);
        request.take = next_take_number(*request.line);
        log_(LogLevel::info, key + ": no line in its name; heard line " +
                                 std::to_string(*request.line) + ", take " +
                                 std::to_string(*request.take));
      }
      IngestOutcome outcome = ingest_take(store_, request);
      log_(outcome.flagged ? LogLevel::warning : LogLevel::info, summary(outcome) + " from " + key);
      for (const std::string& w : outcome.warnings)
        log_(LogLevel::warning, outcome.take_name + ": " + w);
      for (const IngestedStream& s : outcome.streams)
        if (s.placement.flagged)
          log_(LogLevel::warning, outcome.take_name + " " + s.file_name + ": " + s.placement.note);
      if (outcome.change != TakeChange::unchanged) ++ingested_;
      c.done_signature = c.signature;
      done.push_back(std::move(outcome));
    } catch (const Error& e) {
      if (e.code() == Errc::io_error || e.code() == Errc::conflict) {
        // The disk, the catalog's lock, a file still moving: tried again after settling.
        log_(LogLevel::warning, key + ": not ingested yet: " + e.what() + "; trying again");
        status("waiting: " + take + " not ingested yet: " + e.what());
        waiting = true;
        c.changed = std::chrono::steady_clock::now();
      } else {
        // The media or the request is wrong: not retried until the take's files change.
        log_(LogLevel::error, key + ": not ingested: " + e.what());
        c.failed_signature = c.signature;
      }
    }
    if (stop_ && stop_->load()) break;  // stop after the take in hand
  }
  if (attempted && !waiting) status(idle_status());
  return done;
}

std::string DropFolderWatcher::idle_status() const {
  return "idle: " + std::to_string(ingested_) + " takes ingested";
}

void DropFolderWatcher::status(const std::string& line) {
  if (line == last_status_) return;
  last_status_ = line;
  if (options_.on_status) options_.on_status(line);
}

void DropFolderWatcher::run(const std::atomic<bool>& stop) {
  stop_ = &stop;
  ResumeReport resumed = resume_interrupted_ingests(store_);
  for (const IngestOutcome& o : resumed.completed)
    log_(LogLevel::info, "finished an interrupted ingest: " + summary(o));
  for (const std::string& f : resumed.failures)
    log_(LogLevel::error, "could not finish an interrupted ingest: " + f);
  if (std::size_t removed = store_.clear_partial_copies(); removed > 0)
    log_(LogLevel::info,
         "removed " + std::to_string(removed) + " partial copies left by interrupted ingests");
  log_(LogLevel::info, "watching " + folder_ + " for session " + options_.session + " (store " +
                           store_.root() + ")");
  status(idle_status());
  while (!stop.load()) {
    if (options_.on_alive) options_.on_alive();
    poll(std::chrono::milliseconds(250));
  }
  log_(LogLevel::info, "stopped; " + std::to_string(ingested_) + " takes ingested");
}

}  // namespace swh::ingest
