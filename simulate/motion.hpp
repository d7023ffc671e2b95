// Synthetic skeleton motion for the capture simulator: a real skeleton and standing pose (a CMU
// capture), a natural idle sway, and for every phrase an arm gesture in four phases —
// preparation, a stroke whose effort peak (the hand's greatest speed) lands on the phrase's
// pitch accent with a small recorded jitter, a hold, a retraction. Gestures are descriptive
// (shaped by what the phrase says, its content key) or expressive (shaped by its functions).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/bvh.hpp"
#include "swh/gesture_class.hpp"

namespace swh::simulate {

struct PhraseCue {
  double start_s = 0, end_s = 0;
  double accent_s = 0;                 // the pitch accent the stroke must meet
  std::string content_key;             // network edge's content key
  std::vector<std::string> functions;  // network edge's functions
};

struct GestureTruth {
  int phrase = 0;
  GestureClass gesture_class = GestureClass::descriptive;
  std::string key;  // the content key, or the functions joined by ','
  std::string arm;  // "right" or "left"
  double preparation_start_s = 0, stroke_start_s = 0, stroke_peak_s = 0, stroke_end_s = 0;
  double hold_end_s = 0, retraction_end_s = 0;
  double jitter_s = 0;  // stroke peak minus the accent

  struct Phase {
    const char* name;  // "preparation", "stroke", "hold", "retraction"
    double start_s, end_s;
  };
  std::array<Phase, 4> phases() const {
    return {{{"preparation", preparation_start_s, stroke_start_s},
             {"stroke", stroke_start_s, stroke_end_s},
             {"hold", stroke_end_s, hold_end_s},
             {"retraction", hold_end_s, retraction_end_s}}};
  }
};

struct SimulatedMotion {
  formats::BvhMotion bvh;
  std::vector<GestureTruth> gestures;  // one per phrase, unless both arms were still busy
};

inline constexpr double kMotionRate = 120.0;

// `skeleton`: a BVH whose hierarchy and first frame give the body and its standing pose, with
// joints named as CMU captures name them (RightArm, RightForeArm, LeftArm, ...). Times are
// seconds from the take's first audio sample; the motion's first frame falls at `first_frame_s`
// (the capture system's frame clock is not the recorder's). Throws swh::Error
// (invalid_argument) when those joints are missing.
SimulatedMotion perform_gestures(const formats::BvhMotion& skeleton, double duration_s,
                                 const std::vector<PhraseCue>& phrases, std::uint64_t seed,
                                 double first_frame_s = 0);

}  // namespace swh::simulate
