// Ingesting a take into the session store: its files are read whole by the format readers
// (damaged or truncated media is refused), copied in under their SHA-256, synced, and
// registered in one catalog transaction. Ingesting the same files again changes nothing; a
// file that differs from the one stored under the same name makes a new version of the take,
// with a warning; files new to a take join it. Any error leaves the store as it was; an ingest
// killed midway leaves a journal entry that explains what it left and that the next ingest of
// the same files, or `resume_interrupted_ingests`, completes.
//
//   IngestOutcome done = ingest_take(store, {"day1", {"/drop/S01_L003_T02"}});
//   done.take_name   // "L003_T02", done.change == TakeChange::added
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ingest/sync.hpp"
#include "store/store.hpp"
#include "swh/enum_names.hpp"

namespace swh::ingest {

struct IngestRequest {
  std::string session;
  std::vector<std::string> paths;  // one take folder, or the files of one take
  std::optional<int> line, take;   // else read from the folder's or files' names (L003_T02)
  std::string operator_name;
  double tolerance_frames = 1.0;  // see SyncSettings
  // Store short files (less than their headers declare) as they are, with a take warning,
  // rather than refuse them as still being written: the operator's --accept-short, or the
  // daemon once such a file has been closed and unchanged past its grace time.
  bool accept_short = false;
};

enum class TakeChange { added, extended, new_version, unchanged };
inline constexpr EnumNames<TakeChange, 4> kTakeChangeNames{
    "take change", {"added", "extended", "new version", "unchanged"}};

struct IngestedStream {
  StreamKind kind = StreamKind::audio;
  std::string file_name, sha256;
  std::int64_t size = 0;
  bool new_file = false;  // copied into the store by this ingest
  StreamPlacement placement;
};

struct IngestOutcome {
  TakeChange change = TakeChange::added;
  std::string session;
  std::string take_name;  // "L003_T02"
  int line = 0, take = 0, version = 0;
  std::int64_t take_id = 0;
  std::vector<IngestedStream> streams;  // every stream of the take version
  std::vector<std::string> warnings;
  std::vector<std::string> ignored;  // files in the folder that are not media, with why
  bool flagged = false;              // a stream's placements disagree
};

// Whether a delivered file was ingested as it is now (same path, size and modification time),
// so that a watcher can skip it without reading it.
bool already_ingested(store::Store& store, const std::string& path);

// Throws swh::Error: not_found (session, files), invalid_argument (unknown line, no line or
// take, streams not overlapping), format_error (damaged media), conflict (a file still being
// written), io_error. `progress` receives one line per step.
IngestOutcome ingest_take(store::Store& store, const IngestRequest& request,
                          const std::function<void(const std::string&)>& progress = {});

// Every take folder directly inside `folder` (a recorder's card, a simulated session), one
// take each, in name order; other files are left alone.
std::vector<IngestOutcome> ingest_take_folders(store::Store& store, const std::string& session,
                                               const std::string& folder);

// Finishes every ingest whose process died before it was registered (journal entries of
// processes no longer running), returning what each did; a request that now fails (its
// source files gone) is reported in `failures` and its journal entry kept.
struct ResumeReport {
  std::vector<IngestOutcome> completed;
  std::vector<std::string> failures;
};
ResumeReport resume_interrupted_ingests(
    store::Store& store, const std::function<void(const std::string&)>& progress = {});

// Places a stream by hand: recorded as the operator's override (kept in history) and used
// instead of the computed placement from then on. `stream` is a file name or kind of the
// take's latest version. Throws swh::Error (not_found).
void override_sync(store::Store& store, const std::string& session, const std::string& take_name,
                   const std::string& stream, double offset_s, double drift,
                   const std::string& operator_name, const std::string& reason);

// The takes a list of paths names: each folder is a take, and the loose files together make
// one (the last), in the order given.
std::vector<std::vector<std::string>> group_into_takes(const std::vector<std::string>& paths);

// Records an operator's mark (good, bad or unmarked, with a note) on a take's latest version.
void mark_take(store::Store& store, const std::string& session, const std::string& take_name,
               store::TakeMark mark, const std::string& note, const std::string& operator_name);

}  // namespace swh::ingest
