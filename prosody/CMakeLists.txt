pkg_check_modules(FFTWF REQUIRED IMPORTED_TARGET fftw3f)

swh_add_library(swh_prosody SOURCES
  effort.cpp
  epochs.cpp
  frame_grid.cpp
  gestures.cpp
  intensity.cpp
  pitch.cpp
  prominence.cpp
  prosody_json.cpp
  zero_phase_filter.cpp
  PUBLIC_DEPS swh_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::FFTWF
)
