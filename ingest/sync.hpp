// Placing every stream of a take on the session timeline, relative to its reference stream (the
// audio recorder): first by each stream's recorded timecode, then, for streams that heard the
// same sound, by GCC-PHAT cross-correlation against the reference to well under a millisecond,
// with a linear clock drift fitted over windows for long takes. Placements of a stream that
// disagree (bext against LTC, timecode against sound) beyond a tolerance flag the stream
// instead of choosing silently. Details and the figures measured: docs/sync.md.
//
//   TakeSync sync = sync_take(streams, {rates::fps25});
//   sync.streams[i].offset_s   // the stream's first sample, seconds after the reference's
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/frame_rate.hpp"
#include "formats/take_stream.hpp"

namespace swh::ingest {

struct SyncSettings {
  FrameRate session_rate = rates::fps25;
  // Two placements of one stream that differ by more than this many frames of the session's
  // timecode disagree (timecode labels are exact only to their frame).
  double tolerance_frames = 1.0;
  // How far from its timecode placement (or from the reference's start, without timecode) the
  // sound match is looked for.
  double search_s = 2.0;
  // Drift is fitted over windows of this length on streams at least `drift_min_span_s` long;
  // shorter takes drift by too little to measure and are given none.
  double drift_window_s = 2.0;
  double drift_min_span_s = 20.0;
};

struct StreamPlacement {
  double offset_s = 0;    // the stream's first sample or frame, after the reference's first
  double drift = 0;       // its clock runs this fraction fast against the reference
  double confidence = 0;  // 0–1: 1 when two independent placements agree
  std::optional<double> time_of_day_s;  // of its first sample, by the reference's timecode
  std::string method;
  bool flagged = false;  // its placements disagree: not to be used until an operator decides
  std::string note;
};

struct TakeSync {
  std::size_t reference = 0;             // index of the reference stream
  std::vector<StreamPlacement> streams;  // one per input stream, in order
  bool flagged() const;
};

// Throws swh::Error (invalid_argument) when there are no streams, or when a placed stream does
// not overlap the reference in time (the files are not of one take).
TakeSync sync_take(const std::vector<formats::TakeStream>& streams, const SyncSettings& settings);

}  // namespace swh::ingest
