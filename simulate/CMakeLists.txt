pkg_check_modules(SOXR REQUIRED IMPORTED_TARGET soxr)
find_library(ESPEAK_NG espeak-ng REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)

# The capture simulator: synthetic sessions with ground truth for tests, demos and load.
swh_add_library(swh_simulate SOURCES
  camcorder.cpp
  markers.cpp
  motion.cpp
  session.cpp
  speech.cpp
  PUBLIC_DEPS swh_core swh_author swh_ingest
  PRIVATE_DEPS swh_prosody PkgConfig::SOXR ${ESPEAK_NG} opencv_imgproc
)
