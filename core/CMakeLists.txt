swh_add_library(swh_core SOURCES
  crash_point.cpp
  error.cpp
  file.cpp
  frame_rate.cpp
  media_time.cpp
  random.cpp
  rational.cpp
  sha256.cpp
  subprocess.cpp
  text.cpp
  text_encoding.cpp
  time_conversion.cpp
  timecode.cpp
)
