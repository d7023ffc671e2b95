// The catalog's streams, sync results and overrides: schema and queries.
#include "store/catalog_streams.hpp"

#include "store/catalog_migrations.hpp"

namespace swh::store {

namespace migrations {

const char kStreams1[] = R"sql(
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
)sql";

}  // namespace migrations

std::int64_t StreamTable::add(const StreamRecord& s) {
  sqlite::Statement insert = db().prepare(
      "INSERT INTO streams (take_id, kind, file_name, sha256, rate_hz, channels, frames, "
      "duration_s, "
      "start_timecode, timecode_source, details) VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  insert.bind(1, s.take_id)
      .bind(2, kStreamKindNames[s.kind])
      .bind(3, s.file_name)
      .bind(4, s.sha256)
      .bind(5, s.rate_hz);
  insert.bind(6, static_cast<std::int64_t>(s.channels)).bind(7, s.frames).bind(8, s.duration_s);
  insert.bind(9, s.start_timecode).bind(10, s.timecode_source).bind(11, s.details);
  insert.run();
  return db().last_insert_rowid();
}

std::vector<StreamRecord> StreamTable::of_take(std::int64_t take_id) {
  sqlite::Statement query = db().prepare(
      "SELECT id, take_id, kind, file_name, sha256, rate_hz, channels, frames, duration_s, "
      "start_timecode, timecode_source, details FROM streams WHERE take_id = ? ORDER BY id");
  query.bind(1, take_id);
  std::vector<StreamRecord> out;
  while (query.step()) {
    StreamRecord s;
    s.id = query.column_int(0);
    s.take_id = query.column_int(1);
    s.kind = column_kind(query, 2, kStreamKindNames);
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

void StreamTable::set_sync(const SyncRecord& s) {
  sqlite::Statement insert = db().prepare(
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

std::optional<SyncRecord> StreamTable::sync(std::int64_t stream_id) {
  sqlite::Statement query = db().prepare(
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

void StreamTable::add_override(const OverrideRecord& o) {
  sqlite::Statement insert = db().prepare(
      "INSERT INTO sync_overrides (stream_id, offset_s, drift, operator, reason, at) VALUES "
      "(?,?,?,?,?,?)");
  insert.bind(1, o.stream_id).bind(2, o.offset_s).bind(3, o.drift).bind(4, o.operator_name);
  insert.bind(5, o.reason).bind(6, o.at.empty() ? utc_now() : o.at);
  insert.run();
}

std::optional<OverrideRecord> StreamTable::latest_override(std::int64_t stream_id) {
  sqlite::Statement query = db().prepare(
      "SELECT stream_id, offset_s, drift, operator, reason, at FROM sync_overrides "
      "WHERE stream_id = ? ORDER BY id DESC LIMIT 1");
  query.bind(1, stream_id);
  if (!query.step()) return std::nullopt;
  return OverrideRecord{query.column_int(0),  query.column_double(1), query.column_double(2),
                        query.column_text(3), query.column_text(4),   query.column_text(5)};
}

}  // namespace swh::store
