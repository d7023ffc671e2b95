# Skeleton motion: forward kinematics over BVH skeletons, shared by capture (ingest, the
# simulator) and by the synthesis a game links, so it depends on nothing that captures.
swh_add_library(swh_motion SOURCES
  forward_kinematics.cpp
  PUBLIC_DEPS swh_core swh_formats Eigen3::Eigen
)
# Markers solved into that skeleton (marker sets, subject calibration, inverse kinematics):
# capture's side only, so a game does not link it.
swh_add_library(swh_marker_solve SOURCES
  body_model.cpp
  inverse_kinematics.cpp
  marker_frames.cpp
  marker_set.cpp
  marker_solve.cpp
  subject_calibration.cpp
  PUBLIC_DEPS swh_core swh_formats swh_motion Eigen3::Eigen
)
