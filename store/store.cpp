// Content-addressed raw media beside the catalog.
#include "store/store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "core/crash_point.hpp"
#include "core/file.hpp"
#include "core/sha256.hpp"
#include "store/media_hash.hpp"
#include "swh/error.hpp"

namespace swh::store {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kCopyBlock = 1 << 20;

[[noreturn]] void io_failure(const std::string& path, const std::string& doing, int error) {
  ErrorPosition where;
  where.source = path;
  throw Error(Errc::io_error, doing + ": " + std::strerror(error), where,
              error == ENOSPC ? "free space on the store's disk and ingest again"
                              : "check the path and its permissions");
}

// A file descriptor that closes itself.
class FileHandle {
 public:
  FileHandle(const std::string& path, int flags, mode_t mode = 0) : path_(path) {
    fd_ = ::open(path.c_str(), flags | O_CLOEXEC, mode);
    if (fd_ < 0) {
      if (errno == ENOENT) {
        ErrorPosition where;
        where.source = path;
        throw Error(Errc::not_found, "no such file", where, "check the path");
      }
      io_failure(path, "cannot open", errno);
    }
  }
  FileHandle(const FileHandle&) = delete;
  FileHandle& operator=(const FileHandle&) = delete;
  ~FileHandle() {
    if (fd_ >= 0) ::close(fd_);
  }
  int fd() const { return fd_; }
  void close_checked() {
    int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) io_failure(path_, "cannot finish writing", errno);
  }

 private:
  std::string path_;
  int fd_ = -1;
};

// Calls `use` with each block of the file from where it stands to its end.
void read_blocks(const FileHandle& in, const std::string& path,
                 const std::function<void(std::span<const std::uint8_t>)>& use) {
  std::vector<std::uint8_t> block(kCopyBlock);
  for (;;) {
    ssize_t got = ::read(in.fd(), block.data(), block.size());
    if (got < 0) {
      if (errno == EINTR) continue;
      io_failure(path, "cannot read", errno);
    }
    if (got == 0) return;
    use(std::span<const std::uint8_t>(block.data(), static_cast<std::size_t>(got)));
  }
}

std::string home_based(const char* xdg_variable, const std::string& below_home) {
  if (const char* xdg = std::getenv(xdg_variable); xdg && *xdg) return xdg;
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : ".") + "/" + below_home;
}

std::string trim(const std::string& text) {
  std::size_t begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  std::size_t end = text.find_last_not_of(" \t\r");
  return text.substr(begin, end - begin + 1);
}

std::string object_relative_path(const std::string& sha256) {
  return "objects/" + sha256.substr(0, 2) + "/" + sha256;
}

std::string unique_partial_name() {
  static std::atomic<unsigned> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".part";
}

}  // namespace

std::optional<std::string> parse_store_config(std::string_view text, const std::string& source) {
  std::optional<std::string> store;
  std::size_t begin = 0;
  for (int number = 1; begin < text.size(); ++number) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string line(text.substr(begin, end - begin));
    begin = end + 1;
    std::string content = trim(line.substr(0, line.find('#')));
    if (content.empty()) continue;
    std::size_t equals = content.find('=');
    ErrorPosition where;
    where.source = source;
    where.line = number;
    if (equals == std::string::npos) {
      throw Error(Errc::parse_error, "expected `key = value`, found \"" + content + "\"", where,
                  "write for example `store = /srv/swh/store`");
    }
    std::string key = trim(content.substr(0, equals)), value = trim(content.substr(equals + 1));
    if (key != "store")
      throw Error(Errc::parse_error, "unknown setting \"" + key + "\"", where,
                  "the settings are: store");
    if (value.empty())
      throw Error(Errc::parse_error, "`store =` names no folder", where,
                  "write for example `store = /srv/swh/store`");
    store = value;
  }
  return store;
}

StoreLocation resolve_store_location(const std::optional<std::string>& flag) {
  if (flag && !flag->empty()) return {*flag, "--store"};
  if (const char* env = std::getenv("SWH_STORE"); env && *env) return {env, "SWH_STORE"};
  std::string config;
  if (const char* env = std::getenv("SWH_CONFIG"); env && *env) {
    config = env;
  } else {
    config = home_based("XDG_CONFIG_HOME", ".config") + "/swh/swh.conf";
  }
  std::ifstream in(config);
  if (in) {
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (std::optional<std::string> store = parse_store_config(text, config))
      return {*store, "config file " + config};
  }
  return {home_based("XDG_DATA_HOME", ".local/share") + "/swh/store", "default"};
}

namespace {

// A store opened to write must be writable throughout: refused here, by name, rather than by
// SQLite's "attempt to write a readonly database" halfway through an ingest.
void require_writable(const fs::path& base) {
  for (const fs::path& part : {base, base / "objects", base / "partial", base / "catalog.sqlite"}) {
    if (!fs::exists(part) || ::access(part.c_str(), W_OK) == 0) continue;
    const int error = errno;
    ErrorPosition where;
    where.source = base.string();
    throw Error(Errc::io_error,
                error == EROFS ? "the session store is on a read-only file system"
                               : "the session store is not writable by this user (" +
                                     part.filename().string() + ": " + std::strerror(error) + ")",
                where,
                error == EROFS
                    ? "mount it read-write, or copy it to a writable disk; reading commands "
                      "(session status, review export) work as it is"
                    : "run as the store's owner, or give write permission to its folder");
  }
}

}  // namespace

Store Store::open(const std::string& root, Mode mode) {
  fs::path base(root);
  if (mode == Mode::create) {
    std::error_code ec;
    fs::create_directories(base / "objects", ec);
    if (!ec) fs::create_directories(base / "partial", ec);
    if (ec) {
      ErrorPosition where;
      where.source = root;
      throw Error(Errc::io_error, "cannot create the session store: " + ec.message(), where,
                  "choose a writable place with --store");
    }
  } else if (!fs::is_directory(base / "objects")) {
    ErrorPosition where;
    where.source = root;
    throw Error(Errc::not_found, "there is no session store here", where,
                "create a session first (`swh session create --store " + root +
                    " ...`), or give the right --store");
  }
  if (mode != Mode::read_only) require_writable(base);
  store::Catalog::Mode catalog_mode = mode == Mode::read_only    ? store::Catalog::Mode::read_only
                                      : mode == Mode::read_write ? store::Catalog::Mode::read_write
                                                                 : store::Catalog::Mode::create;
  return Store(fs::absolute(base).lexically_normal().string(),
               store::Catalog::open((base / "catalog.sqlite").string(), catalog_mode));
}

std::string Store::absolute(const std::string& relative) const {
  return root_ + "/" + relative;
}

std::string Store::hash_file(const std::string& path) {
  FileHandle in(path, O_RDONLY);
  MediaHasher hasher;
  read_blocks(in, path, [&](std::span<const std::uint8_t> bytes) { hasher.update(bytes); });
  return to_hex(hasher.finish());
}

namespace {

// Appends all of `bytes` to the partial copy, removing it when the disk refuses them.
void write_all(const FileHandle& out, const fs::path& partial,
               std::span<const std::uint8_t> bytes) {
  for (std::size_t written = 0; written < bytes.size();) {
    ssize_t put_now = ::write(out.fd(), bytes.data() + written, bytes.size() - written);
    if (put_now < 0) {
      if (errno == EINTR) continue;
      int error = errno;
      fs::remove(partial);
      io_failure(partial.string(), "cannot write the copy", error);
    }
    written += static_cast<std::size_t>(put_now);
  }
}

void flush_partial(FileHandle& out, const fs::path& partial) {
  if (::fsync(out.fd()) != 0) {
    int error = errno;
    fs::remove(partial);
    io_failure(partial.string(), "cannot flush the copy to disk", error);
  }
  out.close_checked();
}

}  // namespace

StoredObject Store::finish_partial(const std::string& partial_path, const std::string& sha256,
                                   std::int64_t size) {
  const fs::path partial(partial_path);
  StoredObject object;
  object.sha256 = sha256;
  object.size = size;
  object.path = object_relative_path(object.sha256);
  const fs::path final_path = fs::path(root_) / object.path;
  std::error_code ec;
  if (fs::exists(final_path, ec) &&
      static_cast<std::int64_t>(fs::file_size(final_path, ec)) == size) {
    fs::remove(partial);
    object.already_stored = true;
    return object;
  }
  fs::create_directories(final_path.parent_path(), ec);
  if (::chmod(partial.c_str(), 0444) != 0 || ::rename(partial.c_str(), final_path.c_str()) != 0) {
    int error = errno;
    fs::remove(partial);
    io_failure(final_path.string(), "cannot store the copy", error);
  }
  sync_folder(final_path.parent_path().string());
  return object;
}

StoredObject Store::put(const std::string& source,
                        const std::function<void(std::int64_t)>& progress) {
  FileHandle in(source, O_RDONLY);
  struct stat before {};
  if (::fstat(in.fd(), &before) != 0) io_failure(source, "cannot examine", errno);
  if (!S_ISREG(before.st_mode)) {
    ErrorPosition where;
    where.source = source;
    throw Error(Errc::invalid_argument, "not a regular file", where,
                "ingest media files or take folders");
  }
  const fs::path partial = fs::path(root_) / "partial" / unique_partial_name();
  MediaHasher hasher;
  std::int64_t copied = 0;
  {
    FileHandle out(partial.string(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    read_blocks(in, source, [&](std::span<const std::uint8_t> bytes) {
      hasher.update(bytes);
      write_all(out, partial, bytes);
      copied += static_cast<std::int64_t>(bytes.size());
      if (progress) progress(copied);
      crash_point("ingest.copying");
    });
    flush_partial(out, partial);
  }
  struct stat after {};
  if (::fstat(in.fd(), &after) != 0 || after.st_size != before.st_size || after.st_size != copied ||
      after.st_mtim.tv_sec != before.st_mtim.tv_sec ||
      after.st_mtim.tv_nsec != before.st_mtim.tv_nsec) {
    fs::remove(partial);
    ErrorPosition where;
    where.source = source;
    throw Error(Errc::conflict, "the file changed while it was being copied", where,
                "wait until the recorder has finished writing it, then ingest again");
  }
  return finish_partial(partial.string(), to_hex(hasher.finish()), copied);
}

StoredObject Store::put_bytes(std::string_view bytes) {
  const fs::path partial = fs::path(root_) / "partial" / unique_partial_name();
  const std::span<const std::uint8_t> data(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                           bytes.size());
  MediaHasher hasher;
  hasher.update(data);
  {
    FileHandle out(partial.string(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    write_all(out, partial, data);
    flush_partial(out, partial);
  }
  return finish_partial(partial.string(), to_hex(hasher.finish()),
                        static_cast<std::int64_t>(bytes.size()));
}

std::size_t Store::clear_partial_copies() {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(fs::path(root_) / "partial", ec)) {
    // A copy belongs to a live ingest while its process runs: its name starts with the pid.
    std::string name = entry.path().filename().string();
    if (process_running(std::atoll(name.c_str()))) continue;
    if (fs::remove(entry.path(), ec)) ++removed;
  }
  return removed;
}

StoreCheck Store::check(bool rehash) {
  StoreCheck report;
  std::map<std::string, store::ObjectRecord> catalogued;
  for (store::ObjectRecord& o : catalog_.files().objects())
    catalogued.emplace(o.sha256, std::move(o));
  report.objects = catalogued.size();

  std::set<std::string> referenced;
  {
    sqlite::Statement streams = catalog_.database().prepare(
        "SELECT streams.sha256, streams.file_name, takes.name, sessions.name FROM streams "
        "JOIN takes ON takes.id = streams.take_id JOIN sessions ON sessions.id = takes.session_id");
    while (streams.step()) {
      ++report.streams;
      std::string sha = streams.column_text(0);
      referenced.insert(sha);
      if (!catalogued.count(sha)) {
        report.problems.push_back({"stream without object", streams.column_text(1),
                                   "stream of take " + streams.column_text(2) + " in session " +
                                       streams.column_text(3) +
                                       " names an object the catalog lacks"});
      }
    }
    sqlite::Statement grammars = catalog_.database().prepare("SELECT grammar_sha256 FROM sessions");
    while (grammars.step()) referenced.insert(grammars.column_text(0));
    sqlite::Statement takes = catalog_.database().prepare(
        "SELECT takes.name, sessions.name FROM takes JOIN sessions ON sessions.id = "
        "takes.session_id "
        "WHERE NOT EXISTS (SELECT 1 FROM streams WHERE streams.take_id = takes.id)");
    while (takes.step()) {
      report.problems.push_back({"take without streams", takes.column_text(0),
                                 "take of session " + takes.column_text(1) + " has no streams"});
    }
    sqlite::Statement count = catalog_.database().prepare("SELECT count(*) FROM takes");
    if (count.step()) report.takes = static_cast<std::size_t>(count.column_int(0));
  }

  for (const auto& [sha, object] : catalogued) {
    const std::string path = absolute(object.path);
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      report.problems.push_back(
          {"missing object", object.path,
           "the catalog lists it but the file is gone: restore it from backup"});
      continue;
    }
    if (static_cast<std::int64_t>(fs::file_size(path, ec)) != object.size) {
      report.problems.push_back({"damaged object", object.path,
                                 "its size differs from the catalog's: restore it from backup"});
      continue;
    }
    if (rehash && hash_file(path) != sha) {
      report.problems.push_back(
          {"damaged object", object.path,
           "its content no longer matches its SHA-256: restore it from backup"});
    }
    if (!referenced.count(sha)) {
      report.explained.push_back(
          {"unused object", object.path,
           "kept: raw media is never deleted, even when no take version uses it any more"});
    }
  }

  std::vector<store::PendingIngest> pending = catalog_.files().pending_ingests();
  std::string pending_text;
  for (const store::PendingIngest& p : pending) {
    pending_text += (pending_text.empty() ? "" : "; ") + std::string("ingest #") +
                    std::to_string(p.id) + " into session " + p.session + " started " +
                    p.started_at + " by process " + std::to_string(p.pid);
  }
  std::error_code ec;
  for (const auto& shard : fs::directory_iterator(fs::path(root_) / "objects", ec)) {
    for (const auto& entry : fs::directory_iterator(shard.path(), ec)) {
      std::string name = entry.path().filename().string();
      if (catalogued.count(name)) continue;
      std::string relative = "objects/" + shard.path().filename().string() + "/" + name;
      if (!pending.empty()) {
        report.explained.push_back({"object awaiting its catalog entry", relative,
                                    "copied by an ingest that did not finish (" + pending_text +
                                        "); the next ingest of that take adopts it"});
      } else {
        report.problems.push_back(
            {"unregistered object", relative, "no take and no interrupted ingest accounts for it"});
      }
    }
  }
  for (const auto& entry : fs::directory_iterator(fs::path(root_) / "partial", ec)) {
    report.explained.push_back(
        {"partial copy", "partial/" + entry.path().filename().string(),
         "left by an ingest that was interrupted while copying; removed by the next ingest"});
  }
  for (const store::PendingIngest& p : pending) {
    report.explained.push_back(
        {"interrupted ingest", "ingest #" + std::to_string(p.id),
         "into session " + p.session + " started " + p.started_at + " (" + p.request +
             "); the next ingest of the same files, or swh-ingestd, completes it"});
  }
  return report;
}

}  // namespace swh::store
