// The catalog's proposals for analysts, appended as runs.
#include "store/catalog_proposals.hpp"
#include "store/catalog_migrations.hpp"

namespace swh::store {

namespace migrations {

const char kProposals3[] = R"sql(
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
)sql";

}  // namespace migrations

std::int64_t ProposalTable::add_run(const ProposalRunRecord& run,
                                    const std::vector<ProposalRecord>& proposals) {
  sqlite::Statement insert = db().prepare(
      "INSERT INTO proposal_runs (take_id, alignment_id, algorithm, inputs, note, created_at) "
      "VALUES (?,?,?,?,?,?)");
  insert.bind(1, run.take_id).bind(2, run.alignment_id).bind(3, run.algorithm);
  insert.bind(4, run.inputs).bind(5, run.note);
  insert.bind(6, run.created_at.empty() ? utc_now() : run.created_at);
  insert.run();
  const std::int64_t id = db().last_insert_rowid();
  sqlite::Statement row = db().prepare(
      "INSERT INTO proposals (run_id, kind, phrase, side, label, time_s, end_s, score, rank, "
      "gesture, details) VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  for (const ProposalRecord& p : proposals) {
    row.bind(1, id)
        .bind(2, kAnnotationKindNames[p.kind])
        .bind(3, static_cast<std::int64_t>(p.phrase));
    row.bind(4, p.side).bind(5, p.label).bind(6, p.time_s).bind(7, p.end_s).bind(8, p.score);
    row.bind(9, static_cast<std::int64_t>(p.rank)).bind(10, static_cast<std::int64_t>(p.gesture));
    row.bind(11, p.details);
    row.run();
    row.reset();
  }
  return id;
}

std::optional<ProposalRunRecord> ProposalTable::latest_run(std::int64_t take_id) {
  sqlite::Statement query = db().prepare(
      "SELECT id, take_id, alignment_id, algorithm, inputs, note, created_at FROM proposal_runs "
      "WHERE take_id = ? ORDER BY id DESC LIMIT 1");
  query.bind(1, take_id);
  if (!query.step()) return std::nullopt;
  return ProposalRunRecord{query.column_int(0),  query.column_int(1),  query.column_int(2),
                           query.column_text(3), query.column_text(4), query.column_text(5),
                           query.column_text(6)};
}

namespace {

// A proposal's columns, its state being the latest change's action (NULL while as proposed).
constexpr const char* kProposalColumns =
    "SELECT p.id, p.run_id, p.kind, p.phrase, p.side, p.label, p.time_s, p.end_s, p.score, "
    "p.rank, p.gesture, p.details, (SELECT c.action FROM annotation_changes AS c "
    "JOIN annotation_items AS i ON i.id = c.item_id WHERE i.proposal_id = p.id ORDER BY "
    "c.version DESC LIMIT 1) FROM proposals AS p ";

ProposalRecord proposal_row(const sqlite::Statement& row) {
  ProposalRecord p;
  p.id = row.column_int(0);
  p.run_id = row.column_int(1);
  p.kind = column_kind(row, 2, kAnnotationKindNames);
  p.phrase = static_cast<int>(row.column_int(3));
  p.side = row.column_text(4);
  p.label = row.column_text(5);
  p.time_s = row.column_double(6);
  p.end_s = row.column_double(7);
  p.score = row.column_double(8);
  p.rank = static_cast<int>(row.column_int(9));
  p.gesture = static_cast<int>(row.column_int(10));
  p.details = row.column_text(11);
  if (!row.is_null(12)) p.state = column_kind(row, 12, kAnnotationActionNames);
  return p;
}

}  // namespace

std::optional<ProposalRecord> ProposalTable::find(std::int64_t proposal_id) {
  sqlite::Statement query = db().prepare(std::string(kProposalColumns) + "WHERE p.id = ?");
  query.bind(1, proposal_id);
  if (!query.step()) return std::nullopt;
  return proposal_row(query);
}

std::vector<ProposalRecord> ProposalTable::of_run(std::int64_t run_id) {
  sqlite::Statement query =
      db().prepare(std::string(kProposalColumns) +
                   "WHERE p.run_id = ? ORDER BY p.kind, p.phrase, p.rank, p.time_s");
  query.bind(1, run_id);
  std::vector<ProposalRecord> out;
  while (query.step()) out.push_back(proposal_row(query));
  return out;
}

}  // namespace swh::store
