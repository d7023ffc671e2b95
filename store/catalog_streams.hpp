// The catalog's streams of each take, their sync results and operators' sync overrides
// (tables streams, sync_results, sync_overrides).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/stream_kind.hpp"
#include "store/catalog_part.hpp"

namespace swh::store {

struct StreamRecord {
  std::int64_t id = 0;
  std::int64_t take_id = 0;
  StreamKind kind = StreamKind::audio;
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

class StreamTable : public CatalogPart {
 public:
  using CatalogPart::CatalogPart;

  std::int64_t add(const StreamRecord& stream);
  std::vector<StreamRecord> of_take(std::int64_t take_id);  // in the order they were added

  // Replaces the stream's sync result (results are derived; overrides are the history).
  void set_sync(const SyncRecord& sync);
  std::optional<SyncRecord> sync(std::int64_t stream_id);

  void add_override(const OverrideRecord& record);
  std::optional<OverrideRecord> latest_override(std::int64_t stream_id);
};

}  // namespace swh::store
