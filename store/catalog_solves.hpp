// The catalog's skeletons solved from markers (tables subject_calibrations, solved_motions): a
// derived stream of a markers-only take, like its proposals — each with the SHA-256 of what it
// was made from and the solver's version, appended as history, the latest the one used.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/catalog_part.hpp"

namespace swh::store {

// A performer calibrated on one take of the session (motion/subject_calibration.hpp).
struct CalibrationRecord {
  std::int64_t id = 0;
  std::int64_t session_id = 0;
  std::string subject;       // the markers' subject prefix ("Nick01"), or "" when they have none
  std::string marker_set;    // its name
  std::int64_t take_id = 0;  // calibrated on
  std::string inputs;        // SHA-256 of the calibration take's markers, set and skeleton
  std::string solver;        // the solver's version
  double mm_per_unit = 0;
  double rms_mm = 0;
  int frames_used = 0;
  std::string details;  // JSON: bones' lengths, markers' residuals
  std::string created_at;
};

// One take's markers solved into a skeleton, stored as a BVH object.
struct SolvedMotionRecord {
  std::int64_t id = 0;
  std::int64_t take_id = 0;
  std::int64_t markers_stream_id = 0;
  std::int64_t calibration_id = 0;
  std::string sha256;  // the BVH's object
  std::string inputs;  // SHA-256 of the markers, the calibration's inputs, set and skeleton
  std::string solver;
  double mm_per_unit = 0;
  double rms_mm = 0;
  std::int64_t frames = 0;
  double lowest_confidence = 0;
  std::string details;  // JSON: markers found moved, their residuals
  std::string created_at;
};

class SolveTable : public CatalogPart {
 public:
  using CatalogPart::CatalogPart;
  std::int64_t add_calibration(const CalibrationRecord& record);
  std::optional<CalibrationRecord> calibration(std::int64_t id);
  std::int64_t add_motion(const SolvedMotionRecord& record);
  std::optional<SolvedMotionRecord> latest_motion(std::int64_t take_id);
};

}  // namespace swh::store
