# Skeleton motion: forward kinematics over BVH skeletons, shared by capture (ingest, the
# simulator) and by the synthesis a game links, so it depends on nothing that captures.
swh_add_library(swh_motion SOURCES
  forward_kinematics.cpp
  PUBLIC_DEPS swh_core swh_formats Eigen3::Eigen
)
