pkg_check_modules(SOXR REQUIRED IMPORTED_TARGET soxr)
find_library(ESPEAK_NG espeak-ng REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)

# A simulated take's truth.json, its one writer and reader: what the simulator writes and the
# scorers read, on core alone.
swh_add_library(swh_simulate_truth SOURCES
  truth.cpp
  PUBLIC_DEPS swh_core swh_formats nlohmann_json::nlohmann_json
)

# The capture simulator: synthetic sessions with ground truth for tests, demos and load.
swh_add_library(swh_simulate SOURCES
  camcorder.cpp
  markers.cpp
  motion.cpp
  session.cpp
  speech.cpp
  PUBLIC_DEPS swh_core swh_author swh_formats swh_motion swh_simulate_truth
  PRIVATE_DEPS swh_formats_video swh_prosody swh_marker_solve PkgConfig::SOXR ${ESPEAK_NG}
    opencv_imgproc
)

# Scoring against the simulator's truth: what the pipeline made of a simulated session, and the
# automatic stand-in analyst that confirms proposals by the truth (demo and tests).
swh_add_library(swh_simulate_score SOURCES
  demo_analyst.cpp
  session_score.cpp
  truth_score.cpp
  PUBLIC_DEPS swh_core swh_store swh_simulate_truth
  PRIVATE_DEPS swh_review nlohmann_json::nlohmann_json
)
