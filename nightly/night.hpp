// One night of the nightly job (`swh nightly`): the unit database rebuilt from the sessions'
// confirmed annotations into DATABASE.candidate, checked by resynthesis, the configured contexts
// synthesized with each strategy, and compared with the last accepted night. When no check
// fails the candidate replaces the database (atomically, as `swh db build` replaces a file);
// otherwise it is kept as DATABASE.rejected and the database a game ships stays as it was. The
// night's report is written to the reports folder either way; the oldest beyond `keep_nights`
// are removed.
//
//   NightReport night = run_night(store, read_nightly_config("/etc/swh/nightly.json"));
//   night.verdict == "accepted"
#pragma once

#include <functional>
#include <string>

#include "nightly/night_report.hpp"
#include "nightly/nightly_config.hpp"
#include "store/store.hpp"

namespace swh::nightly {

// The report the next night is compared with, in the reports folder.
inline constexpr const char* kLastAccepted = "last-accepted.json";

// Throws swh::Error as the build, the check or the contexts do (not_found: a session, the
// contexts file; io_error: the database or the reports cannot be written); the database stays
// as it was then. `progress` receives a line per stage and per take.
NightReport run_night(store::Store& store, const NightlyConfig& config,
                      const std::function<void(const std::string&)>& progress = {});

}  // namespace swh::nightly
