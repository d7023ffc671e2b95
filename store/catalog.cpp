// The session catalog's schema, migrations and queries.
#include "store/catalog.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iterator>

#include "swh/error.hpp"

namespace swh::store {
namespace {

// PRAGMA application_id of a catalog ("SWHC"), so that another SQLite file is not mistaken
// for one.
constexpr std::int64_t kApplicationId = 0x53574843;

// migrations[v] takes a catalog from schema version v to v + 1. Never edit a released entry:
// append one.
const char* const kMigrations[] = {
    R"sql(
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
CREATE TABLE objects (
  sha256 TEXT PRIMARY KEY,
  size INTEGER NOT NULL,
  path TEXT NOT NULL,
  added_at TEXT NOT NULL
);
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
CREATE TABLE streams (
  id INTEGER PRIMARY KEY,
  take_id INTEGER NOT NULL REFERENCES takes(id),
  kind TEXT NOT NULL CHECK (kind IN ('audio', 'video', 'markers', 'motion')),
  file_name TEXT NOT NULL,
  sha256 TEXT NOT NULL REFERENCES objects(sha256),
  rate_hz REAL NOT NULL,
  channels INTEGER NOT NULL,
  frames INTEGER NOT NULL,
  duration_s REAL NOT NULL,
  start_timecode TEXT NOT NULL,
  timecode_source TEXT NOT NULL,
  details TEXT NOT NULL,
  UNIQUE (take_id, file_name)
);
CREATE INDEX streams_by_take ON streams(take_id);
CREATE TABLE sync_results (
  stream_id INTEGER PRIMARY KEY REFERENCES streams(id),
  offset_s REAL NOT NULL,
  drift REAL NOT NULL,
  confidence REAL NOT NULL CHECK (confidence BETWEEN 0 AND 1),
  time_of_day_s REAL,
  method TEXT NOT NULL,
  flagged INTEGER NOT NULL CHECK (flagged IN (0, 1)),
  note TEXT NOT NULL
);
CREATE TABLE sync_overrides (
  id INTEGER PRIMARY KEY,
  stream_id INTEGER NOT NULL REFERENCES streams(id),
  offset_s REAL NOT NULL,
  drift REAL NOT NULL,
  operator TEXT NOT NULL,
  reason TEXT NOT NULL,
  at TEXT NOT NULL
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
CREATE TABLE pending_ingests (
  id INTEGER PRIMARY KEY,
  session TEXT NOT NULL,
  request TEXT NOT NULL,
  started_at TEXT NOT NULL,
  pid INTEGER NOT NULL
);
CREATE TABLE source_files (
  path TEXT PRIMARY KEY,
  size INTEGER NOT NULL,
  mtime_ns INTEGER NOT NULL,
  sha256 TEXT NOT NULL REFERENCES objects(sha256)
);
)sql",
    // 2: forced alignment (issue 7); script lines keep their network edges, sessions the
    // options their script was written with.
    R"sql(
ALTER TABLE sessions ADD COLUMN renditions INTEGER NOT NULL DEFAULT 1;
ALTER TABLE sessions ADD COLUMN seed INTEGER NOT NULL DEFAULT 1;
ALTER TABLE script_lines ADD COLUMN edges TEXT NOT NULL DEFAULT '';
CREATE TABLE alignments (
  id INTEGER PRIMARY KEY,
  take_id INTEGER NOT NULL REFERENCES takes(id),
  stream_id INTEGER NOT NULL REFERENCES streams(id),
  aligner TEXT NOT NULL,
  text TEXT NOT NULL,
  duration_s REAL NOT NULL,
  score REAL NOT NULL,
  loop_score REAL NOT NULL,
  mismatch REAL NOT NULL,
  suspect INTEGER NOT NULL CHECK (suspect IN (0, 1)),
  suspect_words TEXT NOT NULL,
  generated TEXT NOT NULL,
  note TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX alignments_by_take ON alignments(take_id);
CREATE TABLE aligned_words (
  alignment_id INTEGER NOT NULL REFERENCES alignments(id),
  position INTEGER NOT NULL,
  token TEXT NOT NULL,
  display TEXT NOT NULL,
  variant TEXT NOT NULL,
  pronunciation TEXT NOT NULL,
  start_s REAL NOT NULL,
  end_s REAL NOT NULL,
  mismatch REAL NOT NULL,
  phrase INTEGER NOT NULL,
  PRIMARY KEY (alignment_id, position)
);
CREATE TABLE aligned_phones (
  alignment_id INTEGER NOT NULL REFERENCES alignments(id),
  word INTEGER NOT NULL,
  position INTEGER NOT NULL,
  phone TEXT NOT NULL,
  start_s REAL NOT NULL,
  end_s REAL NOT NULL,
  PRIMARY KEY (alignment_id, word, position)
);
CREATE TABLE aligned_phrases (
  alignment_id INTEGER NOT NULL REFERENCES alignments(id),
  position INTEGER NOT NULL,
  edge_id TEXT NOT NULL,
  text TEXT NOT NULL,
  start_s REAL NOT NULL,
  end_s REAL NOT NULL,
  first_word INTEGER NOT NULL,
  last_word INTEGER NOT NULL,
  PRIMARY KEY (alignment_id, position)
);
)sql",
    // 3: proposals for analysts (issue 8) and the decisions about them, both appended only.
    R"sql(
CREATE TABLE proposal_runs (
  id INTEGER PRIMARY KEY,
  take_id INTEGER NOT NULL REFERENCES takes(id),
  alignment_id INTEGER NOT NULL REFERENCES alignments(id),
  algorithm TEXT NOT NULL,
  inputs TEXT NOT NULL,
  note TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX proposal_runs_by_take ON proposal_runs(take_id);
CREATE TABLE proposals (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES proposal_runs(id),
  kind TEXT NOT NULL CHECK (kind IN ('pitch_accent', 'stroke', 'phase', 'transition')),
  phrase INTEGER NOT NULL,
  side TEXT NOT NULL CHECK (side IN ('', 'left', 'right')),
  label TEXT NOT NULL,
  time_s REAL NOT NULL,
  end_s REAL NOT NULL CHECK (end_s >= time_s),
  score REAL NOT NULL,
  rank INTEGER NOT NULL,
  gesture INTEGER NOT NULL,
  details TEXT NOT NULL
);
CREATE INDEX proposals_by_run ON proposals(run_id);
CREATE TABLE proposal_decisions (
  id INTEGER PRIMARY KEY,
  proposal_id INTEGER NOT NULL REFERENCES proposals(id),
  analyst TEXT NOT NULL,
  action TEXT NOT NULL CHECK (action IN ('confirmed', 'moved', 'rejected')),
  time_s REAL NOT NULL,
  end_s REAL NOT NULL,
  note TEXT NOT NULL,
  decided_at TEXT NOT NULL
);
CREATE INDEX proposal_decisions_by_proposal ON proposal_decisions(proposal_id);
)sql",
    // 4: analysts' annotations (issue 9): items (a changed proposal, an added point, a
    // phrase's gesture class, a note) and their changes with versions, appended only; the
    // decisions of schema 3 become the changes of their proposals' items.
    R"sql(
CREATE TABLE annotation_items (
  id INTEGER PRIMARY KEY,
  take_id INTEGER NOT NULL REFERENCES takes(id),
  proposal_id INTEGER UNIQUE REFERENCES proposals(id),
  kind TEXT NOT NULL CHECK (kind IN ('pitch_accent', 'stroke', 'phase', 'transition',
                                     'gesture_class', 'note')),
  phrase INTEGER NOT NULL,
  side TEXT NOT NULL CHECK (side IN ('', 'left', 'right')),
  created_at TEXT NOT NULL
);
CREATE INDEX annotation_items_by_take ON annotation_items(take_id);
CREATE TABLE annotation_changes (
  id INTEGER PRIMARY KEY,
  item_id INTEGER NOT NULL REFERENCES annotation_items(id),
  version INTEGER NOT NULL CHECK (version > 0),
  base_version INTEGER NOT NULL CHECK (base_version >= 0 AND base_version < version),
  conflict INTEGER NOT NULL CHECK (conflict IN (0, 1)),
  analyst TEXT NOT NULL CHECK (analyst <> ''),
  action TEXT NOT NULL CHECK (action IN ('added', 'confirmed', 'moved', 'rejected',
                                         'classified', 'noted')),
  time_s REAL NOT NULL,
  end_s REAL NOT NULL CHECK (end_s >= time_s),
  label TEXT NOT NULL,
  note TEXT NOT NULL,
  source TEXT NOT NULL,
  at TEXT NOT NULL,
  UNIQUE (item_id, version)
);
INSERT INTO annotation_items (take_id, proposal_id, kind, phrase, side, created_at)
  SELECT r.take_id, p.id, p.kind, p.phrase, p.side, min(d.decided_at)
  FROM proposal_decisions AS d JOIN proposals AS p ON p.id = d.proposal_id
  JOIN proposal_runs AS r ON r.id = p.run_id GROUP BY p.id;
INSERT INTO annotation_changes (item_id, version, base_version, conflict, analyst, action,
                                time_s, end_s, label, note, source, at)
  SELECT i.id, (SELECT count(*) FROM proposal_decisions AS e WHERE e.proposal_id = d.proposal_id
                AND e.id <= d.id),
         (SELECT count(*) FROM proposal_decisions AS e WHERE e.proposal_id = d.proposal_id
                AND e.id < d.id),
         0, coalesce(nullif(d.analyst, ''), 'unknown'), d.action, d.time_s, d.end_s, '', d.note,
         'catalog schema 3', d.decided_at
  FROM proposal_decisions AS d JOIN annotation_items AS i ON i.proposal_id = d.proposal_id;
DROP TABLE proposal_decisions;
)sql",
};
constexpr int kMigrationCount = static_cast<int>(std::size(kMigrations));
static_assert(kMigrationCount == kCatalogSchemaVersion);

std::int64_t pragma_int(sqlite::Database& db, const char* pragma) {
  sqlite::Statement query = db.prepare(std::string("PRAGMA ") + pragma);
  return query.step() ? query.column_int(0) : 0;
}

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

std::string utc_now() {
  auto now = std::chrono::system_clock::now();
  std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[96];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                static_cast<int>(ms));
  return text;
}

Catalog Catalog::open(const std::string& path, Mode mode) {
  ErrorPosition where;
  where.source = path;
  if (mode != Mode::create && !std::filesystem::exists(path)) {
    throw Error(Errc::not_found, "there is no session catalog here", where,
                "create a session first (`swh session create`), or give the right --store");
  }
  sqlite::OpenMode open_mode = mode == Mode::read_only    ? sqlite::OpenMode::read_only
                               : mode == Mode::read_write ? sqlite::OpenMode::read_write
                                                          : sqlite::OpenMode::create;
  Catalog catalog(sqlite::Database::open(path, open_mode));
  sqlite::Database& db = catalog.db_;
  std::int64_t application = pragma_int(db, "application_id");
  std::int64_t version = pragma_int(db, "user_version");
  if (application != kApplicationId) {
    bool empty = false;
    {
      sqlite::Statement tables = db.prepare("SELECT count(*) FROM sqlite_schema");
      empty = tables.step() && tables.column_int(0) == 0;
    }
    if (!empty || mode != Mode::create) {
      throw Error(Errc::format_error, "this SQLite file is not an swh session catalog", where,
                  "give --store the folder of an swh session store");
    }
  }
  if (version > kCatalogSchemaVersion) {
    throw Error(Errc::unsupported,
                "the catalog has schema version " + std::to_string(version) +
                    ", newer than this swh knows (" + std::to_string(kCatalogSchemaVersion) + ")",
                where, "use the swh that wrote it, or a newer one");
  }
  if (version < kCatalogSchemaVersion) {
    if (mode == Mode::read_only) {
      throw Error(
          Errc::unsupported,
          "the catalog has schema version " + std::to_string(version) + " and needs migrating to " +
              std::to_string(kCatalogSchemaVersion),
          where,
          "run any swh command that writes to the store once (for example `swh session list`)");
    }
    sqlite::Transaction migrate(db);
    for (std::int64_t v = version; v < kCatalogSchemaVersion; ++v) db.exec(kMigrations[v]);
    db.exec("PRAGMA application_id=" + std::to_string(kApplicationId));
    db.exec("PRAGMA user_version=" + std::to_string(kCatalogSchemaVersion));
    migrate.commit();
  }
  return catalog;
}

int Catalog::schema_version() {
  return static_cast<int>(pragma_int(db_, "user_version"));
}

std::int64_t Catalog::add_session(const SessionRecord& s,
                                  const std::vector<ScriptLineRecord>& lines) {
  sqlite::Statement insert = db_.prepare(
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
  std::int64_t id = db_.last_insert_rowid();
  sqlite::Statement line = db_.prepare(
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

std::optional<SessionRecord> Catalog::find_session(const std::string& name) {
  sqlite::Statement query = db_.prepare(std::string(kSessionColumns) + "WHERE name = ?");
  query.bind(1, name);
  if (!query.step()) return std::nullopt;
  return session_row(query);
}

std::vector<SessionRecord> Catalog::sessions() {
  sqlite::Statement query = db_.prepare(std::string(kSessionColumns) + "ORDER BY name");
  std::vector<SessionRecord> out;
  while (query.step()) out.push_back(session_row(query));
  return out;
}

std::vector<ScriptLineRecord> Catalog::script_lines(std::int64_t session_id) {
  sqlite::Statement query = db_.prepare(
      "SELECT line, line_id, text, edges FROM script_lines WHERE session_id = ? ORDER BY line");
  query.bind(1, session_id);
  std::vector<ScriptLineRecord> out;
  while (query.step())
    out.push_back({static_cast<int>(query.column_int(0)), query.column_text(1),
                   query.column_text(2), query.column_text(3)});
  return out;
}

std::optional<ScriptLineRecord> Catalog::script_line(std::int64_t session_id, int line) {
  sqlite::Statement query = db_.prepare(
      "SELECT line, line_id, text, edges FROM script_lines WHERE session_id = ? AND line = ?");
  query.bind(1, session_id).bind(2, static_cast<std::int64_t>(line));
  if (!query.step()) return std::nullopt;
  return ScriptLineRecord{static_cast<int>(query.column_int(0)), query.column_text(1),
                          query.column_text(2), query.column_text(3)};
}

std::int64_t Catalog::add_take(const TakeRecord& t) {
  sqlite::Statement insert = db_.prepare(
      "INSERT INTO takes (session_id, line, take, version, name, source, ingested_at) VALUES "
      "(?,?,?,?,?,?,?)");
  insert.bind(1, t.session_id)
      .bind(2, static_cast<std::int64_t>(t.line))
      .bind(3, static_cast<std::int64_t>(t.take));
  insert.bind(4, static_cast<std::int64_t>(t.version)).bind(5, t.name).bind(6, t.source);
  insert.bind(7, t.ingested_at.empty() ? utc_now() : t.ingested_at);
  insert.run();
  return db_.last_insert_rowid();
}

std::vector<TakeRecord> Catalog::takes(std::int64_t session_id) {
  sqlite::Statement query =
      db_.prepare(std::string(kTakeColumns) + "WHERE session_id = ? ORDER BY line, take, version");
  query.bind(1, session_id);
  std::vector<TakeRecord> out;
  while (query.step()) out.push_back(take_row(query));
  return out;
}

std::optional<TakeRecord> Catalog::latest_take(std::int64_t session_id, int line, int take) {
  sqlite::Statement query =
      db_.prepare(std::string(kTakeColumns) +
                  "WHERE session_id = ? AND line = ? AND take = ? ORDER BY version DESC LIMIT 1");
  query.bind(1, session_id)
      .bind(2, static_cast<std::int64_t>(line))
      .bind(3, static_cast<std::int64_t>(take));
  if (!query.step()) return std::nullopt;
  return take_row(query);
}

std::vector<TakeRecord> Catalog::latest_takes(std::int64_t session_id) {
  sqlite::Statement query = db_.prepare(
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

void Catalog::add_object(const ObjectRecord& o) {
  sqlite::Statement insert =
      db_.prepare("INSERT OR IGNORE INTO objects (sha256, size, path, added_at) VALUES (?,?,?,?)");
  insert.bind(1, o.sha256).bind(2, o.size).bind(3, o.path).bind(4, utc_now());
  insert.run();
}

std::optional<ObjectRecord> Catalog::find_object(const std::string& sha256) {
  sqlite::Statement query = db_.prepare("SELECT sha256, size, path FROM objects WHERE sha256 = ?");
  query.bind(1, sha256);
  if (!query.step()) return std::nullopt;
  return ObjectRecord{query.column_text(0), query.column_int(1), query.column_text(2)};
}

std::vector<ObjectRecord> Catalog::objects() {
  sqlite::Statement query = db_.prepare("SELECT sha256, size, path FROM objects ORDER BY sha256");
  std::vector<ObjectRecord> out;
  while (query.step())
    out.push_back({query.column_text(0), query.column_int(1), query.column_text(2)});
  return out;
}

std::int64_t Catalog::add_stream(const StreamRecord& s) {
  sqlite::Statement insert = db_.prepare(
      "INSERT INTO streams (take_id, kind, file_name, sha256, rate_hz, channels, frames, "
      "duration_s, "
      "start_timecode, timecode_source, details) VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  insert.bind(1, s.take_id)
      .bind(2, s.kind)
      .bind(3, s.file_name)
      .bind(4, s.sha256)
      .bind(5, s.rate_hz);
  insert.bind(6, static_cast<std::int64_t>(s.channels)).bind(7, s.frames).bind(8, s.duration_s);
  insert.bind(9, s.start_timecode).bind(10, s.timecode_source).bind(11, s.details);
  insert.run();
  return db_.last_insert_rowid();
}

std::vector<StreamRecord> Catalog::streams(std::int64_t take_id) {
  sqlite::Statement query = db_.prepare(
      "SELECT id, take_id, kind, file_name, sha256, rate_hz, channels, frames, duration_s, "
      "start_timecode, timecode_source, details FROM streams WHERE take_id = ? ORDER BY id");
  query.bind(1, take_id);
  std::vector<StreamRecord> out;
  while (query.step()) {
    StreamRecord s;
    s.id = query.column_int(0);
    s.take_id = query.column_int(1);
    s.kind = query.column_text(2);
    s.file_name = query.column_text(3);
    s.sha256 = query.column_text(4);
    s.rate_hz = query.column_double(5);
    s.channels = static_cast<int>(query.column_int(6));
    s.frames = query.column_int(7);
    s.duration_s = query.column_double(8);
    s.start_timecode = query.column_text(9);
    s.timecode_source = query.column_text(10);
    s.details = query.column_text(11);
    out.push_back(std::move(s));
  }
  return out;
}

void Catalog::set_sync(const SyncRecord& s) {
  sqlite::Statement insert = db_.prepare(
      "INSERT OR REPLACE INTO sync_results (stream_id, offset_s, drift, confidence, time_of_day_s, "
      "method, flagged, note) VALUES (?,?,?,?,?,?,?,?)");
  insert.bind(1, s.stream_id).bind(2, s.offset_s).bind(3, s.drift).bind(4, s.confidence);
  if (s.time_of_day_s) {
    insert.bind(5, *s.time_of_day_s);
  } else {
    insert.bind_null(5);
  }
  insert.bind(6, s.method).bind(7, static_cast<std::int64_t>(s.flagged ? 1 : 0)).bind(8, s.note);
  insert.run();
}

std::optional<SyncRecord> Catalog::sync(std::int64_t stream_id) {
  sqlite::Statement query = db_.prepare(
      "SELECT stream_id, offset_s, drift, confidence, time_of_day_s, method, flagged, note "
      "FROM sync_results WHERE stream_id = ?");
  query.bind(1, stream_id);
  if (!query.step()) return std::nullopt;
  SyncRecord s;
  s.stream_id = query.column_int(0);
  s.offset_s = query.column_double(1);
  s.drift = query.column_double(2);
  s.confidence = query.column_double(3);
  if (!query.is_null(4)) s.time_of_day_s = query.column_double(4);
  s.method = query.column_text(5);
  s.flagged = query.column_int(6) != 0;
  s.note = query.column_text(7);
  return s;
}

void Catalog::add_override(const OverrideRecord& o) {
  sqlite::Statement insert = db_.prepare(
      "INSERT INTO sync_overrides (stream_id, offset_s, drift, operator, reason, at) VALUES "
      "(?,?,?,?,?,?)");
  insert.bind(1, o.stream_id).bind(2, o.offset_s).bind(3, o.drift).bind(4, o.operator_name);
  insert.bind(5, o.reason).bind(6, o.at.empty() ? utc_now() : o.at);
  insert.run();
}

std::optional<OverrideRecord> Catalog::latest_override(std::int64_t stream_id) {
  sqlite::Statement query = db_.prepare(
      "SELECT stream_id, offset_s, drift, operator, reason, at FROM sync_overrides "
      "WHERE stream_id = ? ORDER BY id DESC LIMIT 1");
  query.bind(1, stream_id);
  if (!query.step()) return std::nullopt;
  return OverrideRecord{query.column_int(0),  query.column_double(1), query.column_double(2),
                        query.column_text(3), query.column_text(4),   query.column_text(5)};
}

void Catalog::add_mark(std::int64_t take_id, const MarkRecord& m) {
  sqlite::Statement insert =
      db_.prepare("INSERT INTO take_marks (take_id, mark, note, operator, at) VALUES (?,?,?,?,?)");
  insert.bind(1, take_id).bind(2, m.mark).bind(3, m.note).bind(4, m.operator_name);
  insert.bind(5, m.at.empty() ? utc_now() : m.at);
  insert.run();
}

std::optional<MarkRecord> Catalog::latest_mark(std::int64_t take_id) {
  sqlite::Statement query = db_.prepare(
      "SELECT mark, note, operator, at FROM take_marks WHERE take_id = ? ORDER BY id DESC LIMIT 1");
  query.bind(1, take_id);
  if (!query.step()) return std::nullopt;
  return MarkRecord{query.column_text(0), query.column_text(1), query.column_text(2),
                    query.column_text(3)};
}

void Catalog::add_warning(std::int64_t take_id, const std::string& text) {
  sqlite::Statement insert = db_.prepare("INSERT INTO take_warnings (take_id, text) VALUES (?,?)");
  insert.bind(1, take_id).bind(2, text);
  insert.run();
}

std::vector<std::string> Catalog::warnings(std::int64_t take_id) {
  sqlite::Statement query =
      db_.prepare("SELECT text FROM take_warnings WHERE take_id = ? ORDER BY id");
  query.bind(1, take_id);
  std::vector<std::string> out;
  while (query.step()) out.push_back(query.column_text(0));
  return out;
}

void Catalog::clear_warnings(std::int64_t take_id) {
  sqlite::Statement erase = db_.prepare("DELETE FROM take_warnings WHERE take_id = ?");
  erase.bind(1, take_id);
  erase.run();
}

std::int64_t Catalog::begin_pending(const PendingIngest& p) {
  sqlite::Statement insert = db_.prepare(
      "INSERT INTO pending_ingests (session, request, started_at, pid) VALUES (?,?,?,?)");
  insert.bind(1, p.session)
      .bind(2, p.request)
      .bind(3, p.started_at.empty() ? utc_now() : p.started_at)
      .bind(4, p.pid);
  insert.run();
  return db_.last_insert_rowid();
}

void Catalog::end_pending(std::int64_t id) {
  sqlite::Statement erase = db_.prepare("DELETE FROM pending_ingests WHERE id = ?");
  erase.bind(1, id);
  erase.run();
}

std::vector<PendingIngest> Catalog::pending() {
  sqlite::Statement query =
      db_.prepare("SELECT id, session, request, started_at, pid FROM pending_ingests ORDER BY id");
  std::vector<PendingIngest> out;
  while (query.step()) {
    out.push_back({query.column_int(0), query.column_text(1), query.column_text(2),
                   query.column_text(3), query.column_int(4)});
  }
  return out;
}

void Catalog::remember_source(const SourceRecord& s) {
  sqlite::Statement insert = db_.prepare(
      "INSERT OR REPLACE INTO source_files (path, size, mtime_ns, sha256) VALUES (?,?,?,?)");
  insert.bind(1, s.path).bind(2, s.size).bind(3, s.mtime_ns).bind(4, s.sha256);
  insert.run();
}

std::optional<SourceRecord> Catalog::find_source(const std::string& path) {
  sqlite::Statement query =
      db_.prepare("SELECT path, size, mtime_ns, sha256 FROM source_files WHERE path = ?");
  query.bind(1, path);
  if (!query.step()) return std::nullopt;
  return SourceRecord{query.column_text(0), query.column_int(1), query.column_int(2),
                      query.column_text(3)};
}

}  // namespace swh::store
