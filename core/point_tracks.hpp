// Positions of named points over time — markers of a motion-capture take, or joints of a
// skeleton — in metres, with the frames where each point was not seen: the common form in
// which the codecs (formats/) and forward kinematics (motion/) hand motion to the analyses
// (prosody/).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace swh {

struct PointTracks {
  std::string source;
  double rate_hz = 0;
  std::size_t frames = 0;
  std::vector<std::string> labels;
  // Frame-major: index frame × labels.size() + point.
  std::vector<std::array<double, 3>> positions;
  std::vector<bool> seen;

  std::size_t index(std::size_t frame, std::size_t point) const {
    return frame * labels.size() + point;
  }
};

}  // namespace swh
