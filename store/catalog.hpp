// The session catalog: one SQLite file (WAL, foreign keys, a schema version with migrations)
// that records what the session store holds — sessions and their script lines, takes and
// their versions, the streams of each take with the checksum of its immutable raw file, the
// sync result of every stream, operator marks and overrides (appended, never overwritten),
// and the journal of ingests in progress that lets an interrupted ingest be explained and
// finished. The files themselves are the store's business (store/store.hpp); the catalog
// knows them by SHA-256.
//
//   Catalog catalog = Catalog::open("store/catalog.sqlite", Catalog::Mode::create);
//   sqlite::Transaction change(catalog.database());
//   std::int64_t session = catalog.add_session(record, lines);
//   change.commit();
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sqlite/sqlite.hpp"

namespace swh::store {

// The version this build writes; older catalogs are migrated when opened for writing.
inline constexpr int kCatalogSchemaVersion = 4;

struct SessionRecord {
  std::int64_t id = 0;
  std::string name;
  std::string date;  // yyyy-mm-dd
  std::string performer;
  std::string grammar_path;
  std::string grammar_sha256;
  std::string script_sha256;  // of the script's text, so a changed script is noticed
  std::string timecode_rate;  // the session's timecode rate, "25", "29.97df"
  // The time of day at which the motion-capture system's frame 0 fell (its frame numbers then
  // place each C3D on the timeline); empty when unknown.
  std::string mocap_origin;
  std::string drop_folder;  // where the recorders deliver takes, watched by swh-ingestd
  std::string created_at;
  int renditions = 1;  // the options the script was written with
  std::uint64_t seed = 1;
};

struct ScriptLineRecord {
  int line = 0;
  std::string line_id;  // the script's identifier of the line
  std::string text;
  std::string edges;  // JSON array of the line's network edge ids, in order
};

struct TakeRecord {
  std::int64_t id = 0;
  std::int64_t session_id = 0;
  int line = 0, take = 0;
  int version = 1;     // a different file under the same take name makes a new version
  std::string name;    // "L003 T02"
  std::string source;  // the folder or files it was ingested from
  std::string ingested_at;
};

struct StreamRecord {
  std::int64_t id = 0;
  std::int64_t take_id = 0;
  std::string kind;       // "audio", "video", "markers", "motion"
  std::string file_name;  // as delivered
  std::string sha256;
  double rate_hz = 0;  // samples or frames per second
  int channels = 0;    // audio channels, markers, joints
  std::int64_t frames = 0;
  double duration_s = 0;
  std::string start_timecode;   // as recorded, empty when none
  std::string timecode_source;  // where it came from, or why there is none
  std::string details;          // JSON: format facts worth keeping
};

struct SyncRecord {
  std::int64_t stream_id = 0;
  // Where the stream's first sample or frame lies on the session timeline, in seconds after
  // the take's reference stream (the audio recorder) began, and how fast its clock runs
  // against the reference (1e-6 = 1 ppm fast).
  double offset_s = 0;
  double drift = 0;
  double confidence = 0;                // 0–1
  std::optional<double> time_of_day_s;  // of the first sample, when known
  std::string method;                   // how the offset was found
  bool flagged = false;  // the placements disagree: not to be used until an operator decides
  std::string note;
};

struct OverrideRecord {
  std::int64_t stream_id = 0;
  double offset_s = 0;
  double drift = 0;
  std::string operator_name;
  std::string reason;
  std::string at;
};

struct MarkRecord {
  std::string mark;  // "good", "bad", "unmarked"
  std::string note;
  std::string operator_name;
  std::string at;
};

struct ObjectRecord {
  std::string sha256;
  std::int64_t size = 0;
  std::string path;  // relative to the store
};

struct PendingIngest {
  std::int64_t id = 0;
  std::string session;
  std::string request;  // JSON: what was asked (sources, line, take)
  std::string started_at;
  std::int64_t pid = 0;
};

struct SourceRecord {  // a delivered file already ingested, to skip it without hashing
  std::string path;
  std::int64_t size = 0;
  std::int64_t mtime_ns = 0;
  std::string sha256;
};

struct AlignmentRecord {
  std::int64_t id = 0;
  std::int64_t take_id = 0;
  std::int64_t stream_id = 0;  // the audio aligned
  std::string aligner;         // align::kAlignerVersion
  std::string text;
  double duration_s = 0, score = 0, loop_score = 0, mismatch = 0;
  bool suspect = false;
  std::string suspect_words;  // JSON array
  std::string generated;      // JSON array: pronunciations made by espeak-ng
  std::string note;
  std::string created_at;
};

struct AlignedWordRecord {
  int position = 0;
  std::string token, display, variant, pronunciation;
  double start_s = 0, end_s = 0, mismatch = 0;
  int phrase = 0;
};

struct AlignedPhoneRecord {
  int word = 0, position = 0;
  std::string phone;
  double start_s = 0, end_s = 0;
};

struct AlignedPhraseRecord {
  int position = 0;
  std::string edge_id, text;
  double start_s = 0, end_s = 0;
  int first_word = 0, last_word = 0;
};

// One run of the proposer over a take: what it read and which version proposed.
struct ProposalRunRecord {
  std::int64_t id = 0;
  std::int64_t take_id = 0;
  std::int64_t alignment_id = 0;  // the phrases proposed within
  std::string algorithm;          // review::kProposerVersion
  std::string inputs;             // JSON: what was read (alignment, streams by SHA-256)
  std::string note;
  std::string created_at;
};

// A proposed point or span for analysts. Its state is derived from the analysts' changes to
// the annotation item made of it: "proposed" until one confirms, moves or rejects it.
struct ProposalRecord {
  std::int64_t id = 0;
  std::int64_t run_id = 0;
  std::string kind;   // "pitch_accent", "stroke", "phase", "transition"
  int phrase = -1;    // position in the alignment's phrases; -1 when outside every phrase
  std::string side;   // "left", "right"; empty for speech
  std::string label;  // the word of an accent; a phase's name (preparation, stroke, ...)
  double time_s = 0, end_s = 0;    // on the take's clock (its audio); equal for points
  double score = 0;                // 0–1
  int rank = 0;                    // 1 = the best of its kind in its phrase
  int gesture = -1;                // the stroke and phases of one gesture share it
  std::string details;             // JSON: the parts of the score, landmark flags
  std::string state = "proposed";  // derived: the latest change's action, else "proposed"
};

// What analysts annotate: a proposal they changed, a point or span they added, a phrase's
// gesture class, a note. Its history is a list of changes; its state is the latest change.
struct AnnotationItemRecord {
  std::int64_t id = 0;
  std::int64_t take_id = 0;
  std::int64_t proposal_id = 0;  // 0: added by an analyst
  std::string kind;              // a proposal's kind, or "gesture_class", "note"
  int phrase = -1;
  std::string side;
  std::string created_at;
};

// One change to an item, appended. `base_version` is the version the analyst changed (0: the
// item as proposed or just added); when it is not the latest, the change conflicts with one
// made meanwhile: both are kept and the item is listed until a change based on the latest
// version resolves it.
struct AnnotationChangeRecord {
  std::int64_t id = 0;
  std::int64_t item_id = 0;
  int version = 0;       // this change makes the item's version
  int base_version = 0;  // the version the analyst saw
  bool conflict = false;
  std::string analyst;
  std::string action;            // "added", "confirmed", "moved", "rejected", "classified", "noted"
  double time_s = 0, end_s = 0;  // where the item now is
  std::string label;             // a class, a note's text, an added point's label
  std::string note;
  std::string
      source;  // where it came from: "textgrid FILE", "eaf FILE", "demo analyst (automatic)"
  std::string at;
};

// An item as it stands: its latest change, or the proposal it was made from when none.
struct AnnotationState {
  AnnotationItemRecord item;
  int version = 0;
  std::string state;  // "proposed", or the latest change's action
  double time_s = 0, end_s = 0;
  std::string label;
  std::string analyst;    // of the latest change
  bool conflict = false;  // its latest change conflicts with one made meanwhile
  double score = 0;       // of the proposal it was made from
  int rank = 0;
};

class Catalog {
 public:
  enum class Mode { read_only, read_write, create };
  // Opens (and with `create`, makes) a catalog, migrating an older schema inside one
  // transaction. Throws swh::Error: not_found, format_error (not a catalog), unsupported (made
  // by a newer swh).
  static Catalog open(const std::string& path, Mode mode);

  sqlite::Database& database() { return db_; }
  int schema_version();

  std::int64_t add_session(const SessionRecord& session,
                           const std::vector<ScriptLineRecord>& lines);
  std::optional<SessionRecord> find_session(const std::string& name);
  std::vector<SessionRecord> sessions();
  std::vector<ScriptLineRecord> script_lines(std::int64_t session_id);
  std::optional<ScriptLineRecord> script_line(std::int64_t session_id, int line);

  std::int64_t add_take(const TakeRecord& take);
  // Every version of every take of a session, by line, take and version.
  std::vector<TakeRecord> takes(std::int64_t session_id);
  std::optional<TakeRecord> latest_take(std::int64_t session_id, int line, int take);
  // The latest version of each take of a session, by line and take.
  std::vector<TakeRecord> latest_takes(std::int64_t session_id);

  void add_object(const ObjectRecord& object);  // no change when it is already there
  std::optional<ObjectRecord> find_object(const std::string& sha256);
  std::vector<ObjectRecord> objects();

  std::int64_t add_stream(const StreamRecord& stream);
  std::vector<StreamRecord> streams(std::int64_t take_id);

  // Replaces the stream's sync result (results are derived; overrides are the history).
  void set_sync(const SyncRecord& sync);
  std::optional<SyncRecord> sync(std::int64_t stream_id);

  void add_override(const OverrideRecord& record);
  std::optional<OverrideRecord> latest_override(std::int64_t stream_id);

  void add_mark(std::int64_t take_id, const MarkRecord& mark);
  std::optional<MarkRecord> latest_mark(std::int64_t take_id);

  void add_warning(std::int64_t take_id, const std::string& text);
  std::vector<std::string> warnings(std::int64_t take_id);
  void clear_warnings(std::int64_t take_id);

  std::int64_t begin_pending(const PendingIngest& pending);
  void end_pending(std::int64_t id);
  std::vector<PendingIngest> pending();

  // Alignments are history: each run appends one; the latest is the take's current one.
  std::int64_t add_alignment(const AlignmentRecord& alignment,
                             const std::vector<AlignedWordRecord>& words,
                             const std::vector<AlignedPhoneRecord>& phones,
                             const std::vector<AlignedPhraseRecord>& phrases);
  std::optional<AlignmentRecord> latest_alignment(std::int64_t take_id);
  std::vector<AlignedWordRecord> aligned_words(std::int64_t alignment_id);
  std::vector<AlignedPhoneRecord> aligned_phones(std::int64_t alignment_id);
  std::vector<AlignedPhraseRecord> aligned_phrases(std::int64_t alignment_id);

  // Proposal runs are history: each appends one with its proposals.
  std::int64_t add_proposal_run(const ProposalRunRecord& run,
                                const std::vector<ProposalRecord>& proposals);
  std::optional<ProposalRunRecord> latest_proposal_run(std::int64_t take_id);
  std::vector<ProposalRecord> proposals(std::int64_t run_id);  // by kind, phrase, rank, time
  std::optional<ProposalRecord> proposal(std::int64_t proposal_id);
  // The item of a proposal, made on first use.
  std::int64_t item_of_proposal(std::int64_t proposal_id);
  std::int64_t add_item(const AnnotationItemRecord& item);
  std::optional<AnnotationItemRecord> item(std::int64_t item_id);
  // Appends a change to an item: its version is the next, and it conflicts when its base is not
  // the latest version. Returns the change as stored.
  AnnotationChangeRecord add_change(AnnotationChangeRecord change);
  std::vector<AnnotationChangeRecord> changes(std::int64_t item_id);  // oldest first
  std::optional<AnnotationState> annotation(std::int64_t item_id);
  // An item as it stood at a version of its history (0: as proposed).
  std::optional<AnnotationState> annotation_at(std::int64_t item_id, int version);
  // Every item of a take as it stands: the latest run's proposals (as proposed when no analyst
  // changed them) and the items analysts added, by kind, phrase and time.
  std::vector<AnnotationState> annotations(std::int64_t take_id);
  // How many of a take's items analysts have changed: proposals of any run, points they added,
  // gesture classes, notes.
  std::int64_t changed_items(std::int64_t take_id);

  void remember_source(const SourceRecord& source);
  std::optional<SourceRecord> find_source(const std::string& path);

 private:
  explicit Catalog(sqlite::Database db) : db_(std::move(db)) {}
  sqlite::Database db_;
};

// The current time as ISO 8601 UTC with milliseconds, as the catalog records times.
std::string utc_now();

}  // namespace swh::store
