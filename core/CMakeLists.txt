swh_add_library(swh_core SOURCES
  error.cpp
  frame_rate.cpp
  media_time.cpp
  rational.cpp
  time_conversion.cpp
  timecode.cpp
)
