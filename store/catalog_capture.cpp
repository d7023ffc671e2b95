// The catalog's live capture: cameras and capture takes.
#include "store/catalog_capture.hpp"

#include "store/catalog_migrations.hpp"
#include "swh/error.hpp"

namespace swh::store {

namespace migrations {

const char kCapture5[] = R"sql(
CREATE TABLE cameras (
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  name TEXT NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('aravis', 'v4l2')),
  address TEXT NOT NULL,
  device_id TEXT NOT NULL,
  device TEXT NOT NULL,
  settings TEXT NOT NULL,
  added_at TEXT NOT NULL,
  removed_at TEXT
);
CREATE UNIQUE INDEX cameras_by_name ON cameras(session_id, name) WHERE removed_at IS NULL;
CREATE TABLE capture_takes (
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  line INTEGER NOT NULL,
  take INTEGER NOT NULL CHECK (take > 0),
  folder TEXT NOT NULL,
  requested_at TEXT NOT NULL,
  started_at TEXT NOT NULL DEFAULT '',
  stop_requested_at TEXT NOT NULL DEFAULT '',
  stopped_at TEXT NOT NULL DEFAULT '',
  report TEXT NOT NULL DEFAULT '',
  FOREIGN KEY (session_id, line) REFERENCES script_lines(session_id, line)
);
)sql";

}  // namespace migrations

namespace {

constexpr const char* kCameraColumns =
    "SELECT id, session_id, name, kind, address, device_id, device, settings, added_at FROM "
    "cameras ";
constexpr const char* kTakeColumns =
    "SELECT id, session_id, line, take, folder, requested_at, started_at, stop_requested_at, "
    "stopped_at, report FROM capture_takes ";

CaptureTakeRecord take_row(const sqlite::Statement& row) {
  CaptureTakeRecord t;
  t.id = row.column_int(0);
  t.session_id = row.column_int(1);
  t.line = static_cast<int>(row.column_int(2));
  t.take = static_cast<int>(row.column_int(3));
  t.folder = row.column_text(4);
  t.requested_at = row.column_text(5);
  t.started_at = row.column_text(6);
  t.stop_requested_at = row.column_text(7);
  t.stopped_at = row.column_text(8);
  t.report = row.column_text(9);
  return t;
}

}  // namespace

std::int64_t CaptureTable::add_camera(const CameraRecord& c) {
  for (const CameraRecord& existing : cameras(c.session_id)) {
    if (existing.name == c.name) {
      throw Error(Errc::conflict, "the session already has a camera named " + c.name, {},
                  "choose another name, or remove that camera first");
    }
  }
  sqlite::Statement insert = db().prepare(
      "INSERT INTO cameras (session_id, name, kind, address, device_id, device, settings, "
      "added_at) VALUES (?,?,?,?,?,?,?,?)");
  insert.bind(1, c.session_id).bind(2, c.name).bind(3, std::string(kCameraKindNames[c.kind]));
  insert.bind(4, c.address).bind(5, c.device_id).bind(6, c.device).bind(7, c.settings);
  insert.bind(8, c.added_at.empty() ? utc_now() : c.added_at);
  insert.run();
  return db().last_insert_rowid();
}

std::vector<CameraRecord> CaptureTable::cameras(std::int64_t session_id) {
  sqlite::Statement query = db().prepare(std::string(kCameraColumns) +
                                         "WHERE session_id = ? AND removed_at IS NULL ORDER BY id");
  query.bind(1, session_id);
  std::vector<CameraRecord> out;
  while (query.step()) {
    CameraRecord c;
    c.id = query.column_int(0);
    c.session_id = query.column_int(1);
    c.name = query.column_text(2);
    c.kind = column_kind(query, 3, kCameraKindNames);
    c.address = query.column_text(4);
    c.device_id = query.column_text(5);
    c.device = query.column_text(6);
    c.settings = query.column_text(7);
    c.added_at = query.column_text(8);
    out.push_back(std::move(c));
  }
  return out;
}

void CaptureTable::remove_camera(std::int64_t session_id, const std::string& name) {
  sqlite::Statement update = db().prepare(
      "UPDATE cameras SET removed_at = ? WHERE session_id = ? AND name = ? AND removed_at IS "
      "NULL");
  update.bind(1, utc_now()).bind(2, session_id).bind(3, name);
  update.run();
  if (db().changes() == 0) {
    throw Error(Errc::not_found, "the session has no camera named " + name, {},
                "`swh capture cameras` lists them");
  }
}

std::int64_t CaptureTable::request_take(const CaptureTakeRecord& t) {
  sqlite::Statement insert = db().prepare(
      "INSERT INTO capture_takes (session_id, line, take, folder, requested_at) VALUES "
      "(?,?,?,?,?)");
  insert.bind(1, t.session_id)
      .bind(2, static_cast<std::int64_t>(t.line))
      .bind(3, static_cast<std::int64_t>(t.take));
  insert.bind(4, t.folder).bind(5, utc_now());
  insert.run();
  return db().last_insert_rowid();
}

std::optional<CaptureTakeRecord> CaptureTable::open_take(std::int64_t session_id) {
  sqlite::Statement query = db().prepare(std::string(kTakeColumns) +
                                         "WHERE session_id = ? AND stopped_at = '' ORDER BY id");
  query.bind(1, session_id);
  if (!query.step()) return std::nullopt;
  return take_row(query);
}

std::vector<CaptureTakeRecord> CaptureTable::takes(std::int64_t session_id) {
  sqlite::Statement query =
      db().prepare(std::string(kTakeColumns) + "WHERE session_id = ? ORDER BY id");
  query.bind(1, session_id);
  std::vector<CaptureTakeRecord> out;
  while (query.step()) out.push_back(take_row(query));
  return out;
}

void CaptureTable::mark_started(std::int64_t take_id) {
  sqlite::Statement update =
      db().prepare("UPDATE capture_takes SET started_at = ? WHERE id = ? AND started_at = ''");
  update.bind(1, utc_now()).bind(2, take_id);
  update.run();
}

void CaptureTable::request_stop(std::int64_t take_id) {
  sqlite::Statement update = db().prepare(
      "UPDATE capture_takes SET stop_requested_at = ? WHERE id = ? AND stop_requested_at = ''");
  update.bind(1, utc_now()).bind(2, take_id);
  update.run();
}

void CaptureTable::mark_stopped(std::int64_t take_id, const std::string& report) {
  sqlite::Statement update =
      db().prepare("UPDATE capture_takes SET stopped_at = ?, report = ? WHERE id = ?");
  update.bind(1, utc_now()).bind(2, report).bind(3, take_id);
  update.run();
}

}  // namespace swh::store
