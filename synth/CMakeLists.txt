# The library a game links: it must not pull in capture dependencies (OpenCV, Aravis, V4L2,
# pocketsphinx). tests/synth/link_closure_test checks that.
swh_add_library(swh_synth SOURCES
  costs.cpp
  plan.cpp
  selection.cpp
  time_warp.cpp
  unit_library.cpp
  PUBLIC_DEPS swh_core swh_db swh_author swh_motion Eigen3::Eigen
)
