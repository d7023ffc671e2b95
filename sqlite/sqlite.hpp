// A small RAII layer over SQLite for the session catalog and the unit database: connections
// opened in WAL mode with foreign keys enforced, prepared statements, and transactions that
// roll back unless committed. Every SQLite failure becomes swh::Error naming the file.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace swh::sqlite {

class Statement;

enum class OpenMode { read_only, read_write, create };
// WAL suits a catalog many processes write; a file that is shipped and opened read-only (the
// unit database) keeps a rollback journal, so that reading it needs no -wal or -shm beside it.
enum class Journal { wal, rollback };

class Database {
 public:
  // read_write and create set the journal mode and foreign_keys=ON; every mode waits up to
  // busy_timeout_ms for a lock held by another process before failing.
  static Database open(const std::string& path, OpenMode mode, Journal journal = Journal::wal,
                       int busy_timeout_ms = 5000);

  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  // Runs one or more statements that return no rows.
  void exec(std::string_view sql);
  Statement prepare(std::string_view sql);
  std::int64_t last_insert_rowid() const;
  // Rows the last INSERT, UPDATE or DELETE changed.
  std::int64_t changes() const;
  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }

 private:
  Database(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_ = nullptr;
  std::string path_;
};

class Statement {
 public:
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // Parameters are numbered from 1, as in SQLite.
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view text);
  Statement& bind_null(int index);
  Statement& bind_blob(int index, std::span<const std::byte> bytes);

  // Advances to the next row; false when there are no more.
  bool step();
  // Runs a statement that returns no rows.
  void run();
  void reset();

  bool is_null(int column) const;
  std::int64_t column_int(int column) const;
  double column_double(int column) const;
  std::string column_text(int column) const;
  // Valid until the statement steps, resets or is destroyed.
  std::span<const std::byte> column_blob(int column) const;

 private:
  friend class Database;
  Statement(sqlite3_stmt* stmt, sqlite3* db, std::string path)
      : stmt_(stmt), db_(db), path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& doing) const;
  void check_bind(int rc, int index) const;
  sqlite3_stmt* stmt_ = nullptr;
  sqlite3* db_ = nullptr;  // the connection, for error messages
  std::string path_;
};

// BEGIN IMMEDIATE on construction; rolls back on destruction unless commit() was called, so
// an exception anywhere inside leaves the database as it was.
class Transaction {
 public:
  explicit Transaction(Database& db);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace swh::sqlite
