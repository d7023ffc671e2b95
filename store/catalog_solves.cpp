// The catalog's calibrations and solved motions, appended as history.
#include "store/catalog_solves.hpp"

#include "store/catalog_migrations.hpp"

namespace swh::store {

namespace migrations {

const char kSolves6[] = R"sql(
CREATE TABLE subject_calibrations (
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  subject TEXT NOT NULL,
  marker_set TEXT NOT NULL,
  take_id INTEGER NOT NULL REFERENCES takes(id),
  inputs TEXT NOT NULL,
  solver TEXT NOT NULL,
  mm_per_unit REAL NOT NULL CHECK (mm_per_unit > 0),
  rms_mm REAL NOT NULL,
  frames_used INTEGER NOT NULL,
  details TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE solved_motions (
  id INTEGER PRIMARY KEY,
  take_id INTEGER NOT NULL REFERENCES takes(id),
  markers_stream_id INTEGER NOT NULL REFERENCES streams(id),
  calibration_id INTEGER NOT NULL REFERENCES subject_calibrations(id),
  sha256 TEXT NOT NULL REFERENCES objects(sha256),
  inputs TEXT NOT NULL,
  solver TEXT NOT NULL,
  mm_per_unit REAL NOT NULL CHECK (mm_per_unit > 0),
  rms_mm REAL NOT NULL,
  frames INTEGER NOT NULL,
  lowest_confidence REAL NOT NULL,
  details TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX solved_motions_by_take ON solved_motions(take_id);
)sql";

}  // namespace migrations

std::int64_t SolveTable::add_calibration(const CalibrationRecord& r) {
  sqlite::Statement insert = db().prepare(
      "INSERT INTO subject_calibrations (session_id, subject, marker_set, take_id, inputs, solver, "
      "mm_per_unit, rms_mm, frames_used, details, created_at) VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  insert.bind(1, r.session_id).bind(2, r.subject).bind(3, r.marker_set).bind(4, r.take_id);
  insert.bind(5, r.inputs).bind(6, r.solver).bind(7, r.mm_per_unit).bind(8, r.rms_mm);
  insert.bind(9, static_cast<std::int64_t>(r.frames_used)).bind(10, r.details);
  insert.bind(11, r.created_at.empty() ? utc_now() : r.created_at);
  insert.run();
  return db().last_insert_rowid();
}

std::optional<CalibrationRecord> SolveTable::calibration(std::int64_t id) {
  sqlite::Statement query = db().prepare(
      "SELECT id, session_id, subject, marker_set, take_id, inputs, solver, mm_per_unit, rms_mm, "
      "frames_used, details, created_at FROM subject_calibrations WHERE id = ?");
  query.bind(1, id);
  if (!query.step()) return std::nullopt;
  CalibrationRecord r;
  r.id = query.column_int(0);
  r.session_id = query.column_int(1);
  r.subject = query.column_text(2);
  r.marker_set = query.column_text(3);
  r.take_id = query.column_int(4);
  r.inputs = query.column_text(5);
  r.solver = query.column_text(6);
  r.mm_per_unit = query.column_double(7);
  r.rms_mm = query.column_double(8);
  r.frames_used = static_cast<int>(query.column_int(9));
  r.details = query.column_text(10);
  r.created_at = query.column_text(11);
  return r;
}

std::int64_t SolveTable::add_motion(const SolvedMotionRecord& r) {
  sqlite::Statement insert = db().prepare(
      "INSERT INTO solved_motions (take_id, markers_stream_id, calibration_id, sha256, inputs, "
      "solver, mm_per_unit, rms_mm, frames, lowest_confidence, details, created_at) "
      "VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
  insert.bind(1, r.take_id).bind(2, r.markers_stream_id).bind(3, r.calibration_id);
  insert.bind(4, r.sha256).bind(5, r.inputs).bind(6, r.solver).bind(7, r.mm_per_unit);
  insert.bind(8, r.rms_mm).bind(9, r.frames).bind(10, r.lowest_confidence).bind(11, r.details);
  insert.bind(12, r.created_at.empty() ? utc_now() : r.created_at);
  insert.run();
  return db().last_insert_rowid();
}

std::optional<SolvedMotionRecord> SolveTable::latest_motion(std::int64_t take_id) {
  sqlite::Statement query = db().prepare(
      "SELECT id, take_id, markers_stream_id, calibration_id, sha256, inputs, solver, "
      "mm_per_unit, rms_mm, frames, lowest_confidence, details, created_at FROM solved_motions "
      "WHERE take_id = ? ORDER BY id DESC LIMIT 1");
  query.bind(1, take_id);
  if (!query.step()) return std::nullopt;
  SolvedMotionRecord r;
  r.id = query.column_int(0);
  r.take_id = query.column_int(1);
  r.markers_stream_id = query.column_int(2);
  r.calibration_id = query.column_int(3);
  r.sha256 = query.column_text(4);
  r.inputs = query.column_text(5);
  r.solver = query.column_text(6);
  r.mm_per_unit = query.column_double(7);
  r.rms_mm = query.column_double(8);
  r.frames = query.column_int(9);
  r.lowest_confidence = query.column_double(10);
  r.details = query.column_text(11);
  r.created_at = query.column_text(12);
  return r;
}

}  // namespace swh::store
