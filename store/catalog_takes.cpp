// The catalog's takes, marks and warnings: schema and queries.
#include "store/catalog_takes.hpp"

#include "store/catalog_migrations.hpp"

namespace swh::store {

namespace migrations {

const char kTakes1[] = R"sql(
CREATE TABLE takes (
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL,
  line INTEGER NOT NULL,
  take INTEGER NOT NULL CHECK (take > 0),
  version INTEGER NOT NULL CHECK (version > 0),
  name TEXT NOT NULL,
  source TEXT NOT NULL,
  ingested_at TEXT NOT NULL,
  UNIQUE (session_id, line, take, version),
  FOREIGN KEY (session_id, line) REFERENCES script_lines(session_id, line)
);
CREATE TABLE take_marks (
  id INTEGER PRIMARY KEY,
  take_id INTEGER NOT NULL REFERENCES takes(id),
  mark TEXT NOT NULL CHECK (mark IN ('good', 'bad', 'unmarked')),
  note TEXT NOT NULL,
  operator TEXT NOT NULL,
  at TEXT NOT NULL
);
CREATE TABLE take_warnings (
  id INTEGER PRIMARY KEY,
  take_id INTEGER NOT NULL REFERENCES takes(id),
  text TEXT NOT NULL
);
)sql";

}  // namespace migrations

namespace {

TakeRecord take_row(const sqlite::Statement& row) {
  TakeRecord t;
  t.id = row.column_int(0);
  t.session_id = row.column_int(1);
  t.line = static_cast<int>(row.column_int(2));
  t.take = static_cast<int>(row.column_int(3));
  t.version = static_cast<int>(row.column_int(4));
  t.name = row.column_text(5);
  t.source = row.column_text(6);
  t.ingested_at = row.column_text(7);
  return t;
}
constexpr const char* kTakeColumns =
    "SELECT id, session_id, line, take, version, name, source, ingested_at FROM takes ";

}  // namespace

std::int64_t TakeTable::add(const TakeRecord& t) {
  sqlite::Statement insert = db().prepare(
      "INSERT INTO takes (session_id, line, take, version, name, source, ingested_at) VALUES "
      "(?,?,?,?,?,?,?)");
  insert.bind(1, t.session_id)
      .bind(2, static_cast<std::int64_t>(t.line))
      .bind(3, static_cast<std::int64_t>(t.take));
  insert.bind(4, static_cast<std::int64_t>(t.version)).bind(5, t.name).bind(6, t.source);
  insert.bind(7, t.ingested_at.empty() ? utc_now() : t.ingested_at);
  insert.run();
  return db().last_insert_rowid();
}

std::vector<TakeRecord> TakeTable::all(std::int64_t session_id) {
  sqlite::Statement query =
      db().prepare(std::string(kTakeColumns) + "WHERE session_id = ? ORDER BY line, take, version");
  query.bind(1, session_id);
  std::vector<TakeRecord> out;
  while (query.step()) out.push_back(take_row(query));
  return out;
}

std::optional<TakeRecord> TakeTable::latest(std::int64_t session_id, int line, int take) {
  sqlite::Statement query =
      db().prepare(std::string(kTakeColumns) +
                   "WHERE session_id = ? AND line = ? AND take = ? ORDER BY version DESC LIMIT 1");
  query.bind(1, session_id)
      .bind(2, static_cast<std::int64_t>(line))
      .bind(3, static_cast<std::int64_t>(take));
  if (!query.step()) return std::nullopt;
  return take_row(query);
}

std::vector<TakeRecord> TakeTable::latest_versions(std::int64_t session_id) {
  sqlite::Statement query = db().prepare(
      std::string(kTakeColumns) +
      "WHERE session_id = ? AND version = (SELECT max(version) FROM takes AS later WHERE "
      "later.session_id = takes.session_id AND later.line = takes.line AND later.take = "
      "takes.take) "
      "ORDER BY line, take");
  query.bind(1, session_id);
  std::vector<TakeRecord> out;
  while (query.step()) out.push_back(take_row(query));
  return out;
}

void TakeTable::add_mark(std::int64_t take_id, const MarkRecord& m) {
  sqlite::Statement insert =
      db().prepare("INSERT INTO take_marks (take_id, mark, note, operator, at) VALUES (?,?,?,?,?)");
  insert.bind(1, take_id).bind(2, kTakeMarkNames[m.mark]).bind(3, m.note).bind(4, m.operator_name);
  insert.bind(5, m.at.empty() ? utc_now() : m.at);
  insert.run();
}

std::optional<MarkRecord> TakeTable::latest_mark(std::int64_t take_id) {
  sqlite::Statement query = db().prepare(
      "SELECT mark, note, operator, at FROM take_marks WHERE take_id = ? ORDER BY id DESC LIMIT 1");
  query.bind(1, take_id);
  if (!query.step()) return std::nullopt;
  return MarkRecord{column_kind(query, 0, kTakeMarkNames), query.column_text(1),
                    query.column_text(2), query.column_text(3)};
}

void TakeTable::add_warning(std::int64_t take_id, const std::string& text) {
  sqlite::Statement insert = db().prepare("INSERT INTO take_warnings (take_id, text) VALUES (?,?)");
  insert.bind(1, take_id).bind(2, text);
  insert.run();
}

std::vector<std::string> TakeTable::warnings(std::int64_t take_id) {
  sqlite::Statement query =
      db().prepare("SELECT text FROM take_warnings WHERE take_id = ? ORDER BY id");
  query.bind(1, take_id);
  std::vector<std::string> out;
  while (query.step()) out.push_back(query.column_text(0));
  return out;
}

void TakeTable::clear_warnings(std::int64_t take_id) {
  sqlite::Statement erase = db().prepare("DELETE FROM take_warnings WHERE take_id = ?");
  erase.bind(1, take_id);
  erase.run();
}

}  // namespace swh::store
