// Solving a session's markers-only takes in the store (`swh solve --session S`): each performer
// (the markers' subject) calibrated once, on one take of theirs, then every take of theirs
// solved on that body, on threads; the solved skeletons stored as objects and recorded as a
// derived stream of their takes with what they were made from (catalog solves()), which the
// analysis (review/take_analysis.hpp) then uses in place of the markers: propose, review and
// `swh db build` get motion units from them.
//
//   SessionSolve run = solve_session(store, "day1", {});
//   for (const TakeSolve& t : run.takes) ...
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "motion/marker_frames.hpp"
#include "motion/marker_solve.hpp"
#include "store/store.hpp"

namespace swh::motion {

// What a solved motion was made by: a solve by another version is made again.
inline constexpr const char* kSolverVersion = "swh-solve 1";
inline constexpr const char* kDefaultSkeleton = "/usr/share/assimp/models/BVH/01_01.bvh";

struct SessionSolveOptions {
  std::optional<std::string> take;  // one take ("L003_T02"), else every markers-only take
  std::string marker_set;           // a marker-set file; empty: Plug-in Gait full body
  std::string skeleton = kDefaultSkeleton;
  // The take each performer is calibrated on; default: their first take in the session.
  std::optional<std::string> calibrate_on;
  std::string subject;  // the subject to solve in takes that hold several
  LabUp up = LabUp::z;
  bool force = false;  // solve again what is solved from the same inputs by this solver
  int threads = 0;     // 0: one per core
};

struct SubjectCalibrated {
  std::string subject;  // the markers' prefix, "" when they have none
  std::string take;
  int frames_used = 0;
  double rms_mm = 0;
  double mm_per_unit = 0;
};

struct TakeSolve {
  std::string take;
  std::string subject;
  bool skipped = false;  // solved already, from the same inputs, by this solver
  bool solved = false;
  std::size_t frames = 0;
  double rms_mm = 0;
  double lowest_confidence = 0;
  std::vector<MovedMarker> moved;
  std::string sha256;  // the solved skeleton's object
  std::string note;    // why it was not solved
};

struct SessionSolve {
  std::vector<SubjectCalibrated> calibrations;
  std::vector<TakeSolve> takes;  // in the session's order of lines and takes
};

// Throws swh::Error: not_found (session, take, the calibration take), invalid_argument (the
// marker set does not fit the skeleton), io_error. A take that cannot be solved (its markers
// lack the set's) is reported in its TakeSolve, the others solved.
SessionSolve solve_session(store::Store& store, const std::string& session,
                           const SessionSolveOptions& options,
                           const std::function<void(const std::string&)>& progress = {});

}  // namespace swh::motion
