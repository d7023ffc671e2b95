# The library a game links: it must not pull in capture dependencies (OpenCV, Aravis, V4L2,
# pocketsphinx). tests/synth/link_closure_test checks that.
swh_add_library(swh_synth SOURCES
  batch.cpp
  costs.cpp
  motion_track.cpp
  plan.cpp
  psola.cpp
  selection.cpp
  speech_track.cpp
  time_warp.cpp
  unit_library.cpp
  utterance.cpp
  PUBLIC_DEPS swh_core swh_unitdb swh_author swh_formats swh_motion Eigen3::Eigen nlohmann_json::nlohmann_json
)
