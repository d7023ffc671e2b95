# Skeleton motion: forward kinematics over BVH skeletons, shared by capture (ingest, the
# simulator) and by the synthesis a game links, so it depends on nothing that captures.
swh_add_library(swh_motion SOURCES
  body_model.cpp
  forward_kinematics.cpp
  inverse_kinematics.cpp
  marker_frames.cpp
  marker_set.cpp
  marker_solve.cpp
  subject_calibration.cpp
  PUBLIC_DEPS swh_core swh_formats Eigen3::Eigen
)
