// Analysts' annotation items and their changes, appended with versions; states derived.
#include "store/catalog_annotations.hpp"

#include <map>

#include "store/catalog_migrations.hpp"
#include "store/catalog_proposals.hpp"
#include "swh/error.hpp"

namespace swh::store {

namespace migrations {

const char kAnnotations4[] = R"sql(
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
)sql";

// An analyst's undo back to the proposal: a seventh action. SQLite cannot change a CHECK, so
// the table is made again with it and its rows copied as they are.
const char kAnnotations7[] = R"sql(
CREATE TABLE annotation_changes_7 (
  id INTEGER PRIMARY KEY,
  item_id INTEGER NOT NULL REFERENCES annotation_items(id),
  version INTEGER NOT NULL CHECK (version > 0),
  base_version INTEGER NOT NULL CHECK (base_version >= 0 AND base_version < version),
  conflict INTEGER NOT NULL CHECK (conflict IN (0, 1)),
  analyst TEXT NOT NULL CHECK (analyst <> ''),
  action TEXT NOT NULL CHECK (action IN ('added', 'confirmed', 'moved', 'rejected',
                                         'classified', 'noted', 'reverted')),
  time_s REAL NOT NULL,
  end_s REAL NOT NULL CHECK (end_s >= time_s),
  label TEXT NOT NULL,
  note TEXT NOT NULL,
  source TEXT NOT NULL,
  at TEXT NOT NULL,
  UNIQUE (item_id, version)
);
INSERT INTO annotation_changes_7 SELECT * FROM annotation_changes;
DROP TABLE annotation_changes;
ALTER TABLE annotation_changes_7 RENAME TO annotation_changes;
)sql";

}  // namespace migrations
namespace {

constexpr const char* kItemColumns =
    "SELECT id, take_id, coalesce(proposal_id, 0), kind, phrase, side, created_at FROM "
    "annotation_items ";

AnnotationItemRecord item_row(const sqlite::Statement& row) {
  return {row.column_int(0),
          row.column_int(1),
          row.column_int(2),
          column_kind(row, 3, kAnnotationKindNames),
          static_cast<int>(row.column_int(4)),
          row.column_text(5),
          row.column_text(6)};
}

constexpr const char* kChangeColumns =
    "SELECT id, item_id, version, base_version, conflict, analyst, action, time_s, end_s, label, "
    "note, source, at FROM annotation_changes ";

AnnotationChangeRecord change_row(const sqlite::Statement& row) {
  AnnotationChangeRecord c;
  c.id = row.column_int(0);
  c.item_id = row.column_int(1);
  c.version = static_cast<int>(row.column_int(2));
  c.base_version = static_cast<int>(row.column_int(3));
  c.conflict = row.column_int(4) != 0;
  c.analyst = row.column_text(5);
  c.action = column_kind(row, 6, kAnnotationActionNames);
  c.time_s = row.column_double(7);
  c.end_s = row.column_double(8);
  c.label = row.column_text(9);
  c.note = row.column_text(10);
  c.source = row.column_text(11);
  c.at = row.column_text(12);
  return c;
}

// The item as a change left it. A change to a proposal's item keeps the proposal's label
// unless it gives one; an added item's label is always its change's.
void take_change(AnnotationState& s, const AnnotationChangeRecord& c) {
  s.version = c.version;
  s.state = c.action == AnnotationAction::reverted ? std::nullopt
                                                   : std::optional<AnnotationAction>(c.action);
  s.time_s = c.time_s;
  s.end_s = c.end_s;
  if (!c.label.empty() || s.item.proposal_id == 0) s.label = c.label;
  s.analyst = c.analyst;
  s.conflict = c.conflict;
}

}  // namespace

std::int64_t AnnotationTable::add_item(const AnnotationItemRecord& item) {
  sqlite::Statement insert = db().prepare(
      "INSERT INTO annotation_items (take_id, proposal_id, kind, phrase, side, created_at) VALUES "
      "(?,?,?,?,?,?)");
  insert.bind(1, item.take_id);
  if (item.proposal_id != 0) insert.bind(2, item.proposal_id);
  insert.bind(3, kAnnotationKindNames[item.kind])
      .bind(4, static_cast<std::int64_t>(item.phrase))
      .bind(5, item.side);
  insert.bind(6, item.created_at.empty() ? utc_now() : item.created_at);
  insert.run();
  return db().last_insert_rowid();
}

std::int64_t AnnotationTable::item_of_proposal(std::int64_t proposal_id) {
  sqlite::Statement find = db().prepare("SELECT id FROM annotation_items WHERE proposal_id = ?");
  find.bind(1, proposal_id);
  if (find.step()) return find.column_int(0);
  sqlite::Statement proposal = db().prepare(
      "SELECT r.take_id, p.kind, p.phrase, p.side FROM proposals AS p JOIN proposal_runs AS r ON "
      "r.id = p.run_id WHERE p.id = ?");
  proposal.bind(1, proposal_id);
  if (!proposal.step()) {
    throw Error(Errc::not_found, "the catalog has no proposal " + std::to_string(proposal_id), {},
                "export the take again: its proposals changed");
  }
  return add_item({0, proposal.column_int(0), proposal_id,
                   column_kind(proposal, 1, kAnnotationKindNames),
                   static_cast<int>(proposal.column_int(2)), proposal.column_text(3), ""});
}

std::optional<AnnotationItemRecord> AnnotationTable::item(std::int64_t item_id) {
  sqlite::Statement query = db().prepare(std::string(kItemColumns) + "WHERE id = ?");
  query.bind(1, item_id);
  if (!query.step()) return std::nullopt;
  return item_row(query);
}

AnnotationChangeRecord AnnotationTable::add_change(AnnotationChangeRecord change) {
  sqlite::Statement latest =
      db().prepare("SELECT coalesce(max(version), 0) FROM annotation_changes WHERE item_id = ?");
  latest.bind(1, change.item_id);
  const int current = latest.step() ? static_cast<int>(latest.column_int(0)) : 0;
  if (change.base_version > current || change.base_version < 0) {
    throw Error(Errc::invalid_argument,
                "a change based on version " + std::to_string(change.base_version) + " of item " +
                    std::to_string(change.item_id) + ", which has only " + std::to_string(current),
                {}, "export the take again and edit that");
  }
  change.version = current + 1;
  change.conflict = change.base_version != current;
  if (change.at.empty()) change.at = utc_now();
  sqlite::Statement insert = db().prepare(
      "INSERT INTO annotation_changes (item_id, version, base_version, conflict, analyst, action, "
      "time_s, end_s, label, note, source, at) VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
  insert.bind(1, change.item_id).bind(2, static_cast<std::int64_t>(change.version));
  insert.bind(3, static_cast<std::int64_t>(change.base_version));
  insert.bind(4, static_cast<std::int64_t>(change.conflict ? 1 : 0)).bind(5, change.analyst);
  insert.bind(6, kAnnotationActionNames[change.action])
      .bind(7, change.time_s)
      .bind(8, change.end_s)
      .bind(9, change.label);
  insert.bind(10, change.note).bind(11, change.source).bind(12, change.at);
  insert.run();
  change.id = db().last_insert_rowid();
  return change;
}

std::vector<AnnotationChangeRecord> AnnotationTable::changes(std::int64_t item_id) {
  sqlite::Statement query =
      db().prepare(std::string(kChangeColumns) + "WHERE item_id = ? ORDER BY version");
  query.bind(1, item_id);
  std::vector<AnnotationChangeRecord> out;
  while (query.step()) out.push_back(change_row(query));
  return out;
}

std::optional<AnnotationState> AnnotationTable::state(std::int64_t item_id) {
  std::optional<AnnotationItemRecord> found = item(item_id);
  if (!found) return std::nullopt;
  AnnotationState s;
  s.item = *found;
  if (found->proposal_id != 0) {
    if (std::optional<ProposalRecord> p = ProposalTable(db()).find(found->proposal_id)) {
      s.time_s = p->time_s;
      s.end_s = p->end_s;
      s.label = p->label;
      s.score = p->score;
      s.rank = p->rank;
    }
  }
  sqlite::Statement latest =
      db().prepare(std::string(kChangeColumns) + "WHERE item_id = ? ORDER BY version DESC LIMIT 1");
  latest.bind(1, item_id);
  if (latest.step()) {
    take_change(s, change_row(latest));
  }
  return s;
}

std::optional<AnnotationState> AnnotationTable::state_at(std::int64_t item_id, int version) {
  std::optional<AnnotationState> s = state(item_id);
  if (!s || version == s->version) return s;
  if (version > s->version || version < 0) return std::nullopt;
  s->version = version;
  s->conflict = false;
  if (version == 0) {
    std::optional<ProposalRecord> p =
        s->item.proposal_id ? ProposalTable(db()).find(s->item.proposal_id) : std::nullopt;
    if (!p) return std::nullopt;  // an added item has no version 0
    s->state.reset();
    s->time_s = p->time_s;
    s->end_s = p->end_s;
    s->label = p->label;
    s->analyst.clear();
    return s;
  }
  take_change(*s, changes(item_id)[static_cast<std::size_t>(version - 1)]);
  return s;
}

std::vector<AnnotationState> AnnotationTable::of_take(std::int64_t take_id) {
  std::vector<AnnotationState> out;
  // The latest run's proposals, each as its item stands or as proposed.
  if (std::optional<ProposalRunRecord> run = ProposalTable(db()).latest_run(take_id)) {
    // The run's proposals that analysts changed, by proposal, in one query.
    sqlite::Statement changed = db().prepare(
        "SELECT i.proposal_id, i.id FROM annotation_items AS i JOIN proposals AS p ON p.id = "
        "i.proposal_id WHERE p.run_id = ?");
    changed.bind(1, run->id);
    std::map<std::int64_t, std::int64_t> item_of;
    while (changed.step()) item_of[changed.column_int(0)] = changed.column_int(1);
    for (const ProposalRecord& p : ProposalTable(db()).of_run(run->id)) {
      if (auto found = item_of.find(p.id); found != item_of.end()) {
        out.push_back(*state(found->second));
        continue;
      }
      AnnotationState s;
      s.item = {0, take_id, p.id, p.kind, p.phrase, p.side, ""};
      s.time_s = p.time_s;
      s.end_s = p.end_s;
      s.label = p.label;
      s.score = p.score;
      s.rank = p.rank;
      out.push_back(std::move(s));
    }
  }
  // Then what analysts added, and the items of proposals of older runs.
  sqlite::Statement others = db().prepare(
      std::string(kItemColumns) +
      "WHERE take_id = ? AND (proposal_id IS NULL OR proposal_id NOT IN (SELECT p.id FROM "
      "proposals AS p WHERE p.run_id = (SELECT max(id) FROM proposal_runs WHERE take_id = ?))) "
      "ORDER BY id");
  others.bind(1, take_id).bind(2, take_id);
  std::vector<std::int64_t> ids;
  while (others.step()) ids.push_back(others.column_int(0));
  for (std::int64_t id : ids) out.push_back(*state(id));
  return out;
}

std::int64_t AnnotationTable::changed_items(std::int64_t take_id) {
  sqlite::Statement query = db().prepare(
      "SELECT count(DISTINCT i.id) FROM annotation_items AS i JOIN annotation_changes AS c ON "
      "c.item_id = i.id WHERE i.take_id = ?");
  query.bind(1, take_id);
  return query.step() ? query.column_int(0) : 0;
}

}  // namespace swh::store
