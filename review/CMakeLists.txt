find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
# What analysts review: the measurements of a stored take, the proposals made from them, the
# take's picture, and review in Praat or ELAN.
swh_add_library(swh_review SOURCES
  agreement.cpp
  review_changes.cpp
  review_eaf.cpp
  review_status.cpp
  review_status_json.cpp
  review_textgrid.cpp
  session_proposals.cpp
  session_proposals_json.cpp
  take_analysis.cpp
  take_plot.cpp
  PUBLIC_DEPS swh_core nlohmann_json::nlohmann_json swh_formats swh_store swh_prosody
  PRIVATE_DEPS swh_align swh_formats_media swh_motion opencv_imgproc
  opencv_imgcodecs
)
