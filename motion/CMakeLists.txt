# Skeleton motion: forward kinematics over BVH skeletons, shared by capture (ingest, the
# simulator) and by the synthesis a game links, so it depends on nothing that captures.
swh_add_library(swh_motion SOURCES
  forward_kinematics.cpp
  PUBLIC_DEPS swh_core swh_formats Eigen3::Eigen
)
# Markers solved into that skeleton (marker sets, subject calibration, inverse kinematics):
# capture's side only, so a game does not link it.
# Also built under ThreadSanitizer by tests/CMakeLists.txt (motion_tsan_tests).
set(SWH_MARKER_SOLVE_SOURCES body_model.cpp inverse_kinematics.cpp marker_frames.cpp marker_set.cpp
    marker_solve.cpp subject_calibration.cpp CACHE INTERNAL "")
swh_add_library(swh_marker_solve SOURCES
  ${SWH_MARKER_SOLVE_SOURCES}
  PUBLIC_DEPS swh_core swh_formats swh_motion Eigen3::Eigen
)

# A session's markers-only takes solved and stored (`swh solve --session`).
swh_add_library(swh_session_solve SOURCES
  session_solve.cpp
  PUBLIC_DEPS swh_marker_solve swh_store
  PRIVATE_DEPS nlohmann_json::nlohmann_json
)
