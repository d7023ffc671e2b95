// SQLite connection, statement and transaction wrappers.
#include "sqlite/sqlite.hpp"

#include <sqlite3.h>

#include <cerrno>
#include <utility>

#include "swh/error.hpp"

namespace swh::sqlite {
namespace {

[[noreturn]] void fail(sqlite3* db, const std::string& path, const std::string& doing) {
  ErrorPosition where;
  where.source = path;
  int code = db ? sqlite3_extended_errcode(db) : SQLITE_ERROR;
  std::string detail = db ? sqlite3_errmsg(db) : "out of memory";
  Errc errc = Errc::io_error;
  int primary = code & 0xff;
  if (primary == SQLITE_CONSTRAINT)
    errc = Errc::conflict;
  else if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB)
    errc = Errc::format_error;
  else if (primary == SQLITE_ERROR)
    errc = Errc::invalid_argument;
  // SQLite reports a full disk as SQLITE_FULL or, for its WAL index, as an I/O error whose
  // errno is ENOSPC; a read-only file system as SQLITE_READONLY or an I/O error with EROFS.
  // (The errno is the connection's last, so it is read only with an I/O error.)
  const int system_errno = db && primary == SQLITE_IOERR ? sqlite3_system_errno(db) : 0;
  if (primary == SQLITE_FULL || system_errno == ENOSPC) {
    throw Error(Errc::io_error, doing + ": the disk holding the database is full", where,
                "free space on that disk and try again; the database is as it was");
  }
  if (primary == SQLITE_READONLY || system_errno == EROFS) {
    throw Error(Errc::io_error, doing + ": the database cannot be written (" + detail + ")", where,
                "check that its disk is mounted read-write and the file is writable");
  }
  std::string hint;
  if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED) {
    hint = "another process holds the database; try again when it has finished";
  } else if (primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT) {
    hint = "the file is not an intact SQLite database";
  } else if (primary == SQLITE_CANTOPEN) {
    hint = "check that the folder exists and is writable";
  }
  throw Error(errc, doing + ": " + detail + " (SQLite code " + std::to_string(code) + ")", where,
              hint);
}

}  // namespace

Database Database::open(const std::string& path, OpenMode mode, Journal journal,
                        int busy_timeout_ms) {
  int flags = SQLITE_OPEN_NOMUTEX;
  switch (mode) {
    case OpenMode::read_only:
      flags |= SQLITE_OPEN_READONLY;
      break;
    case OpenMode::read_write:
      flags |= SQLITE_OPEN_READWRITE;
      break;
    case OpenMode::create:
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
  }
  sqlite3* handle = nullptr;
  int rc = sqlite3_open_v2(path.c_str(), &handle, flags, nullptr);
  Database db(handle, path);  // closes the handle even when opening failed
  if (rc != SQLITE_OK) fail(handle, path, "cannot open the database");
  sqlite3_extended_result_codes(handle, 1);
  sqlite3_busy_timeout(handle, busy_timeout_ms);
  if (mode != OpenMode::read_only)
    db.exec(journal == Journal::wal ? "PRAGMA journal_mode=WAL" : "PRAGMA journal_mode=DELETE");
  db.exec("PRAGMA foreign_keys=ON");
  return db;
}

Database::Database(Database&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)) {}

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    if (db_) sqlite3_close_v2(db_);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

Database::~Database() {
  if (db_) sqlite3_close_v2(db_);
}

void Database::exec(std::string_view sql) {
  std::string text(sql);
  // PRAGMA journal_mode returns a row; sqlite3_exec discards it.
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) {
    fail(db_, path_, "cannot run '" + text.substr(0, 80) + "'");
  }
}

Statement Database::prepare(std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr) !=
      SQLITE_OK) {
    fail(db_, path_, "cannot prepare '" + std::string(sql.substr(0, 80)) + "'");
  }
  return Statement(stmt, db_, path_);
}

std::int64_t Database::last_insert_rowid() const {
  return sqlite3_last_insert_rowid(db_);
}

std::int64_t Database::changes() const {
  return sqlite3_changes64(db_);
}

Statement::Statement(Statement&& other) noexcept
    : stmt_(std::exchange(other.stmt_, nullptr)), db_(other.db_), path_(std::move(other.path_)) {}

Statement::~Statement() {
  if (stmt_) sqlite3_finalize(stmt_);
}

void Statement::fail(const std::string& doing) const {
  swh::sqlite::fail(db_, path_,
                    doing + " in '" + std::string(sqlite3_sql(stmt_)).substr(0, 80) + "'");
}

void Statement::check_bind(int rc, int index) const {
  if (rc != SQLITE_OK) fail("cannot bind parameter " + std::to_string(index));
}

Statement& Statement::bind(int index, std::int64_t value) {
  check_bind(sqlite3_bind_int64(stmt_, index, value), index);
  return *this;
}
Statement& Statement::bind(int index, double value) {
  check_bind(sqlite3_bind_double(stmt_, index, value), index);
  return *this;
}
Statement& Statement::bind(int index, std::string_view text) {
  // SQLite binds a null pointer as NULL; an empty view (whose data() may be null) is text.
  const char* bytes = text.data() ? text.data() : "";
  check_bind(
      sqlite3_bind_text(stmt_, index, bytes, static_cast<int>(text.size()), SQLITE_TRANSIENT),
      index);
  return *this;
}
Statement& Statement::bind_null(int index) {
  check_bind(sqlite3_bind_null(stmt_, index), index);
  return *this;
}

Statement& Statement::bind_blob(int index, std::span<const std::byte> bytes) {
  // A zero-length blob with a null pointer would bind NULL: give SQLite a valid pointer.
  static constexpr std::byte kNothing{};
  check_bind(sqlite3_bind_blob64(stmt_, index, bytes.empty() ? &kNothing : bytes.data(),
                                 bytes.size(), SQLITE_TRANSIENT),
             index);
  return *this;
}

bool Statement::step() {
  int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail("cannot run the statement");
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::is_null(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}
std::int64_t Statement::column_int(int column) const {
  return sqlite3_column_int64(stmt_, column);
}
double Statement::column_double(int column) const {
  return sqlite3_column_double(stmt_, column);
}
std::string Statement::column_text(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_, column);
  int size = sqlite3_column_bytes(stmt_, column);
  return text ? std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(size))
              : std::string();
}

std::span<const std::byte> Statement::column_blob(int column) const {
  const void* data = sqlite3_column_blob(stmt_, column);
  const int size = sqlite3_column_bytes(stmt_, column);
  if (!data || size <= 0) return {};
  return {static_cast<const std::byte*>(data), static_cast<std::size_t>(size)};
}

Transaction::Transaction(Database& db) : db_(db) {
  db_.exec("BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
  if (open_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  db_.exec("COMMIT");
  open_ = false;
}

}  // namespace swh::sqlite
