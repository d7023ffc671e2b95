find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)

# What analysts review: the measurements of a stored take, the proposals made from them, and
# the take's picture.
swh_add_library(swh_review SOURCES
  demo_analyst.cpp
  eaf.cpp
  review_changes.cpp
  review_eaf.cpp
  review_status.cpp
  review_textgrid.cpp
  session_proposals.cpp
  session_score.cpp
  take_analysis.cpp
  take_plot.cpp
  truth_score.cpp
  PUBLIC_DEPS swh_core swh_db swh_ingest swh_prosody
  PRIVATE_DEPS swh_align nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs PkgConfig::LIBXML2
)
