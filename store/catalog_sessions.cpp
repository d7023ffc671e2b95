// The catalog's sessions and script lines: schema and queries.
#include "store/catalog_sessions.hpp"

#include "store/catalog_migrations.hpp"

namespace swh::store {

namespace migrations {

const char kSessions1[] = R"sql(
CREATE TABLE sessions (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  date TEXT NOT NULL,
  performer TEXT NOT NULL,
  grammar_path TEXT NOT NULL,
  grammar_sha256 TEXT NOT NULL,
  script_sha256 TEXT NOT NULL,
  timecode_rate TEXT NOT NULL,
  mocap_origin TEXT NOT NULL,
  drop_folder TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE script_lines (
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  line INTEGER NOT NULL,
  line_id TEXT NOT NULL,
  text TEXT NOT NULL,
  PRIMARY KEY (session_id, line)
);
)sql";

const char kSessions2[] = R"sql(
ALTER TABLE sessions ADD COLUMN renditions INTEGER NOT NULL DEFAULT 1;
ALTER TABLE sessions ADD COLUMN seed INTEGER NOT NULL DEFAULT 1;
ALTER TABLE script_lines ADD COLUMN edges TEXT NOT NULL DEFAULT '';
)sql";

}  // namespace migrations

namespace {

SessionRecord session_row(const sqlite::Statement& row) {
  SessionRecord s;
  s.id = row.column_int(0);
  s.name = row.column_text(1);
  s.date = row.column_text(2);
  s.performer = row.column_text(3);
  s.grammar_path = row.column_text(4);
  s.grammar_sha256 = row.column_text(5);
  s.script_sha256 = row.column_text(6);
  s.timecode_rate = row.column_text(7);
  s.mocap_origin = row.column_text(8);
  s.drop_folder = row.column_text(9);
  s.created_at = row.column_text(10);
  s.renditions = static_cast<int>(row.column_int(11));
  s.seed = static_cast<std::uint64_t>(row.column_int(12));
  return s;
}
constexpr const char* kSessionColumns =
    "SELECT id, name, date, performer, grammar_path, grammar_sha256, script_sha256, timecode_rate, "
    "mocap_origin, drop_folder, created_at, renditions, seed FROM sessions ";

}  // namespace

std::int64_t SessionTable::add(const SessionRecord& s, const std::vector<ScriptLineRecord>& lines) {
  sqlite::Statement insert = db().prepare(
      "INSERT INTO sessions (name, date, performer, grammar_path, grammar_sha256, script_sha256, "
      "timecode_rate, mocap_origin, drop_folder, created_at, renditions, seed) "
      "VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
  insert.bind(1, s.name).bind(2, s.date).bind(3, s.performer).bind(4, s.grammar_path);
  insert.bind(5, s.grammar_sha256).bind(6, s.script_sha256).bind(7, s.timecode_rate);
  insert.bind(8, s.mocap_origin)
      .bind(9, s.drop_folder)
      .bind(10, s.created_at.empty() ? utc_now() : s.created_at)
      .bind(11, static_cast<std::int64_t>(s.renditions))
      .bind(12, static_cast<std::int64_t>(s.seed));
  insert.run();
  std::int64_t id = db().last_insert_rowid();
  sqlite::Statement line = db().prepare(
      "INSERT INTO script_lines (session_id, line, line_id, text, edges) VALUES (?,?,?,?,?)");
  for (const ScriptLineRecord& l : lines) {
    line.bind(1, id)
        .bind(2, static_cast<std::int64_t>(l.line))
        .bind(3, l.line_id)
        .bind(4, l.text)
        .bind(5, l.edges);
    line.run();
    line.reset();
  }
  return id;
}

std::optional<SessionRecord> SessionTable::find(const std::string& name) {
  sqlite::Statement query = db().prepare(std::string(kSessionColumns) + "WHERE name = ?");
  query.bind(1, name);
  if (!query.step()) return std::nullopt;
  return session_row(query);
}

std::vector<SessionRecord> SessionTable::all() {
  sqlite::Statement query = db().prepare(std::string(kSessionColumns) + "ORDER BY name");
  std::vector<SessionRecord> out;
  while (query.step()) out.push_back(session_row(query));
  return out;
}

std::vector<ScriptLineRecord> SessionTable::lines(std::int64_t session_id) {
  sqlite::Statement query = db().prepare(
      "SELECT line, line_id, text, edges FROM script_lines WHERE session_id = ? ORDER BY line");
  query.bind(1, session_id);
  std::vector<ScriptLineRecord> out;
  while (query.step())
    out.push_back({static_cast<int>(query.column_int(0)), query.column_text(1),
                   query.column_text(2), query.column_text(3)});
  return out;
}

std::optional<ScriptLineRecord> SessionTable::line(std::int64_t session_id, int line) {
  sqlite::Statement query = db().prepare(
      "SELECT line, line_id, text, edges FROM script_lines WHERE session_id = ? AND line = ?");
  query.bind(1, session_id).bind(2, static_cast<std::int64_t>(line));
  if (!query.step()) return std::nullopt;
  return ScriptLineRecord{static_cast<int>(query.column_int(0)), query.column_text(1),
                          query.column_text(2), query.column_text(3)};
}

}  // namespace swh::store
