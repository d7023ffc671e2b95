find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)

# Preview videos of synthesized utterances. Not part of swh_synth: it draws with OpenCV and
# encodes with libav, which a game does not link.
swh_add_library(swh_preview SOURCES
  utterance_preview.cpp
  PUBLIC_DEPS swh_core swh_motion nlohmann_json::nlohmann_json
  PRIVATE_DEPS swh_formats_video opencv_core opencv_imgproc
)
