// How far the review of a session has come (`swh review status`): per take, how many phrases
// have a confirmed accent and a gesture class, how many proposals are decided and which items
// are in conflict; per analyst, how many changes they made.
//
//   SessionReview r = review_status(store, "day1");
//   r.takes[0].phrases_with_accent, r.analysts["ana"]
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "store/store.hpp"

namespace swh::review {

struct TakeReview {
  std::string take;
  bool proposed = false;  // swh has proposed for it
  std::size_t phrases = 0;
  std::size_t phrases_with_accent = 0;     // an accent confirmed, moved there or added
  std::size_t phrases_classified = 0;      // a gesture class given
  std::size_t proposals = 0, decided = 0;  // accent and stroke proposals, and those decided
  std::vector<std::string> conflicts;      // "p12: moved by ben on version 1, ana made 2"
  bool done() const {
    return proposed && phrases_with_accent == phrases && phrases_classified == phrases &&
           conflicts.empty();
  }
};

struct SessionReview {
  std::vector<TakeReview> takes;
  std::map<std::string, std::size_t> analysts;  // changes made, per analyst
};

// Throws swh::Error (not_found) for an unknown session.
SessionReview review_status(store::Store& store, const std::string& session);

}  // namespace swh::review
