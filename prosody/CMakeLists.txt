swh_add_library(swh_prosody SOURCES
  zero_phase_filter.cpp
  PUBLIC_DEPS swh_core
)
