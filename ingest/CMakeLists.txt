pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(LTC REQUIRED IMPORTED_TARGET ltc)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswresample)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio)

swh_add_library(swh_ingest SOURCES
  audio.cpp
  audio_lag.cpp
  drop_folder.cpp
  byte_reader.cpp
  c3d_reader.cpp
  c3d_writer.cpp
  ltc.cpp
  point_tracks.cpp
  probe.cpp
  session.cpp
  store.cpp
  sync.cpp
  take_ingest.cpp
  take_stream.cpp
  video.cpp
  video_writer.cpp
  PUBLIC_DEPS swh_core swh_db swh_motion Eigen3::Eigen opencv_core opencv_videoio
  opencv_imgproc
  PRIVATE_DEPS swh_author nlohmann_json::nlohmann_json PkgConfig::SNDFILE PkgConfig::LTC PkgConfig::LIBAV PkgConfig::FFTW
)
