# Every file codec. swh_formats reads and writes on the small codec libraries alone (libsndfile,
# libltc, libxml2), so whatever reads a C3D, a BVH or a WAV links no OpenCV, libav or SQLite
# (tests/link checks it). Video, through libav and OpenCV, is a target of its own, and so is
# what needs every format at once: probing any file and reading any capture file as a stream.
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(LTC REQUIRED IMPORTED_TARGET ltc)
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswresample)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio)

swh_add_library(swh_formats SOURCES
  audio.cpp
  broadcast_wav_writer.cpp
  bvh.cpp
  c3d_reader.cpp
  c3d_writer.cpp
  eaf.cpp
  header_probe.cpp
  ltc.cpp
  point_tracks.cpp
  probe_report_json.cpp
  textgrid.cpp
  xml_tree.cpp
  PUBLIC_DEPS swh_core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::SNDFILE PkgConfig::LTC PkgConfig::LIBXML2
)

swh_add_library(swh_formats_video SOURCES
  browser_video.cpp
  camera_file_writer.cpp
  video.cpp
  video_writer.cpp
  PUBLIC_DEPS swh_formats opencv_core opencv_videoio
  PRIVATE_DEPS PkgConfig::LIBAV opencv_imgproc
)

swh_add_library(swh_formats_media SOURCES
  probe.cpp
  take_stream.cpp
  PUBLIC_DEPS swh_formats
  PRIVATE_DEPS swh_formats_video
)
