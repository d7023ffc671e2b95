// Analysts' changes from edited files, described and stored.
#include "review/review_changes.hpp"

#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"

namespace swh::review {

std::string describe(const PlannedChange& c) {
  std::string what = c.kind;
  for (char& ch : what)
    if (ch == '_') ch = ' ';
  std::string name = c.proposal_id ? "#p" + std::to_string(c.proposal_id)
                                   : (c.item_id ? "#i" + std::to_string(c.item_id) : "(new)");
  char times[96];
  if (c.action == "moved") {
    std::snprintf(times, sizeof times, " %.3f s -> %.3f s", c.from_s, c.time_s);
  } else if (c.end_s > c.time_s) {
    std::snprintf(times, sizeof times, " %.3f-%.3f s", c.time_s, c.end_s);
  } else {
    std::snprintf(times, sizeof times, " at %.3f s", c.time_s);
  }
  std::string out = c.action + " " + what + " " + name;
  if (c.phrase >= 0) out += " (phrase " + std::to_string(c.phrase) + ")";
  if (!c.side.empty()) out += " " + c.side;
  out += times;
  if (!c.label.empty()) out += " \"" + c.label + "\"";
  return out;
}

AppliedChanges apply_changes(db::Catalog& catalog, const db::TakeRecord& take,
                             const std::vector<PlannedChange>& changes, const std::string& analyst,
                             const std::string& source) {
  if (analyst.empty()) {
    throw Error(Errc::invalid_argument, "a change needs the analyst who made it", {},
                "give --analyst NAME");
  }
  AppliedChanges done;
  db::Transaction change(catalog.database());
  for (const PlannedChange& c : changes) {
    std::int64_t item = c.item_id;
    if (c.proposal_id != 0) {
      item = catalog.item_of_proposal(c.proposal_id);
    } else if (item == 0) {
      item = catalog.add_item({0, take.id, 0, c.kind, c.phrase, c.side, ""});
    } else if (std::optional<db::AnnotationItemRecord> found = catalog.item(item);
               !found || found->take_id != take.id) {
      throw Error(Errc::not_found,
                  "take " + take.name + " has no annotation item " + std::to_string(item), {},
                  "export the take again and edit that file");
    }
    db::AnnotationChangeRecord record;
    record.item_id = item;
    record.base_version = c.base_version;
    record.analyst = analyst;
    record.action = c.action;
    record.time_s = c.time_s;
    record.end_s = c.end_s;
    record.label = c.label;
    record.source = source;
    done.conflicts += catalog.add_change(record).conflict;
    ++done.changes;
  }
  change.commit();
  return done;
}

std::string item_key(const db::AnnotationState& s) {
  return s.item.proposal_id != 0
             ? "p" + std::to_string(s.item.proposal_id) + "." + std::to_string(s.version)
             : "i" + std::to_string(s.item.id) + "." + std::to_string(s.version);
}

bool parse_item_key(const std::string& label, ItemKey& key) {
  const std::size_t hash = label.rfind('#');
  if (hash == std::string::npos || hash + 2 >= label.size()) return false;
  const char kind = label[hash + 1];
  if (kind != 'p' && kind != 'i') return false;
  const char* start = label.c_str() + hash + 2;
  char* end = nullptr;
  const long long id = std::strtoll(start, &end, 10);
  if (end == start || *end != '.' || id <= 0) return false;
  const char* version_start = end + 1;
  const long version = std::strtol(version_start, &end, 10);
  if (end == version_start || version < 0) return false;
  for (; *end; ++end)
    if (*end != ' ' && *end != '\t') return false;  // the key ends the label
  key = {kind == 'p', static_cast<std::int64_t>(id), static_cast<int>(version)};
  return true;
}

}  // namespace swh::review
