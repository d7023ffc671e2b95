# Skeleton motion: the BVH format and forward kinematics, shared by capture (ingest, the
# simulator) and by the synthesis a game links, so it depends on nothing that captures.
swh_add_library(swh_motion SOURCES
  bvh.cpp
  PUBLIC_DEPS swh_core Eigen3::Eigen
)
