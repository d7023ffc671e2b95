// The SQLite layer against a real database file: WAL, foreign keys, transactions, errors.
#include "sqlite/sqlite.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::sqlite {
namespace {

class SqliteTest : public swh::testing::TempFolderTest {
 protected:
  static std::int64_t count(Database& db, const char* table) {
    Statement s = db.prepare(std::string("SELECT count(*) FROM ") + table);
    EXPECT_TRUE(s.step());
    return s.column_int(0);
  }

  static Database catalog(const std::string& file) {
    Database db = Database::open(file, OpenMode::create);
    db.exec(
        "CREATE TABLE session(id INTEGER PRIMARY KEY, performer TEXT NOT NULL);"
        "CREATE TABLE take(id INTEGER PRIMARY KEY, session INTEGER NOT NULL REFERENCES "
        "session(id), line INTEGER, note TEXT);");
    return db;
  }
};

TEST_F(SqliteTest, OpensInWalModeWithForeignKeys) {
  Database db = catalog(path("catalog.db"));
  Statement mode = db.prepare("PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.column_text(0), "wal");
  Statement fk = db.prepare("PRAGMA foreign_keys");
  ASSERT_TRUE(fk.step());
  EXPECT_EQ(fk.column_int(0), 1);
  try {
    db.exec("INSERT INTO take(session, line) VALUES (99, 1)");
    FAIL() << "a take of a missing session was stored";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::conflict);
    EXPECT_EQ(e.where().source, path("catalog.db"));
    EXPECT_NE(std::string(e.what()).find("FOREIGN KEY"), std::string::npos) << e.what();
  }
}

TEST_F(SqliteTest, BindStepAndColumns) {
  Database db = catalog(path("catalog.db"));
  Statement insert = db.prepare("INSERT INTO session(performer) VALUES (?1)");
  insert.bind(1, std::string_view("Ana")).run();
  std::int64_t session = db.last_insert_rowid();
  Statement take = db.prepare("INSERT INTO take(session, line, note) VALUES (?1, ?2, ?3)");
  take.bind(1, session).bind(2, std::int64_t{4}).bind_null(3).run();
  take.bind(1, session).bind(2, std::int64_t{5}).bind(3, std::string_view("good ✓")).run();
  Statement select = db.prepare("SELECT line, note, line * 0.5 FROM take ORDER BY line");
  ASSERT_TRUE(select.step());
  EXPECT_EQ(select.column_int(0), 4);
  EXPECT_TRUE(select.is_null(1));
  ASSERT_TRUE(select.step());
  EXPECT_EQ(select.column_text(1), "good ✓");
  EXPECT_DOUBLE_EQ(select.column_double(2), 2.5);
  EXPECT_FALSE(select.step());
  // An empty view is empty text, never NULL (a default std::string_view has no data at all).
  insert.bind(1, std::string_view()).run();
  Statement empty = db.prepare("SELECT performer FROM session WHERE id = ?1");
  empty.bind(1, db.last_insert_rowid());
  ASSERT_TRUE(empty.step());
  EXPECT_FALSE(empty.is_null(0));
  EXPECT_EQ(empty.column_text(0), "");
}

TEST_F(SqliteTest, TransactionRollsBackUnlessCommitted) {
  Database db = catalog(path("catalog.db"));
  db.exec("INSERT INTO session(performer) VALUES ('Ana')");
  try {
    Transaction tx(db);
    db.exec("INSERT INTO take(session, line) VALUES (1, 1)");
    db.exec("INSERT INTO take(session, line) VALUES (42, 2)");  // fails: no session 42
    tx.commit();
  } catch (const Error&) {
  }
  EXPECT_EQ(count(db, "take"), 0) << "the first insert was rolled back with the failed one";
  {
    Transaction tx(db);
    db.exec("INSERT INTO take(session, line) VALUES (1, 1)");
    tx.commit();
  }
  Database reopened = Database::open(path("catalog.db"), OpenMode::read_only);
  EXPECT_EQ(count(reopened, "take"), 1);
}

TEST_F(SqliteTest, ReadOnlyRefusesWrites) {
  { catalog(path("catalog.db")); }
  Database db = Database::open(path("catalog.db"), OpenMode::read_only);
  EXPECT_THROW(db.exec("INSERT INTO session(performer) VALUES ('x')"), Error);
}

TEST_F(SqliteTest, ClearErrorsForMissingAndForeignFiles) {
  try {
    Database::open(path("absent.db"), OpenMode::read_write);
    FAIL() << "opened a missing database";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::io_error);
    EXPECT_EQ(e.where().source, path("absent.db"));
  }
  std::ofstream(path("notes.txt")) << "this is not a database, just some text long enough";
  try {
    Database::open(path("notes.txt"), OpenMode::read_write);
    FAIL() << "opened a text file as a database";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::format_error) << e.what();
    EXPECT_NE(e.hint().find("not an intact SQLite database"), std::string::npos);
  }
  Database db = catalog(path("catalog.db"));
  EXPECT_THROW(db.prepare("SELECT nonsense FROM nowhere"), Error);
}

}  // namespace
}  // namespace swh::sqlite
