// One analyst's decision from the review page (`POST /api/take/T/decisions`), checked on the
// server as though the browser were hostile — a known item of this take, a version it has
// had, a time inside the take, an action its kind allows, a class swh knows — then stored at
// once as one change through the annotation model (review/review_changes.hpp): made on an
// older version than the item's latest, it is kept as a conflict, never lost.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "review/review_changes.hpp"
#include "store/catalog.hpp"

namespace swh::studio {

// The request body: {analyst, key ("p12" a proposal, "i7" an item; absent: a new point),
// version (the one the analyst saw), action (confirmed, moved, rejected, classified, added),
// time_s, end_s, label; a new point's kind, phrase and side}.
//
// Throws swh::Error: invalid_argument naming the field and what is wrong; conflict for a take
// not aligned yet (no phrases, no length to check a time against).
review::PlannedChange parse_decision(store::Catalog& catalog, const store::TakeRecord& take,
                                     const nlohmann::json& body, std::string& analyst);

// Stores it; returns the item as it now stands ({key, version, state, conflict, ...}, as
// items_view lists items).
nlohmann::json store_decision(store::Catalog& catalog, const store::TakeRecord& take,
                              const review::PlannedChange& change, const std::string& analyst);

}  // namespace swh::studio
