// An utterance realised from its plan (paper, section 3.3.2): the spliced speech, the warped and
// blended motion, and the timeline that says where every phrase, word, chosen unit, pitch peak
// and gesture lies — per gesture the BML sync points (start, ready, strokeStart, stroke,
// strokeEnd, relax, end) so that game engines and BML realizers can use it.
//
//   Utterance u = realize(file, library, plan, {});
//   write_utterance(u, "out/utterance");   // utterance.wav, utterance.bvh, utterance.json
#pragma once

#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "synth/motion_track.hpp"
#include "synth/speech_track.hpp"

namespace swh::synth {

struct RealizeOptions {
  SpliceOptions speech;
  MotionOptions motion;
};

struct Utterance {
  SpeechTrack speech;
  MotionTrack motion;
  nlohmann::json timeline;
};

Utterance realize(unitdb::UnitDatabase& file, const UnitLibrary& library, const UtterancePlan& plan,
                  const RealizeOptions& options);

// Writes STEM.wav (float, the recordings' rate), STEM.bvh and STEM.json. Throws swh::Error
// (io_error) naming the file that cannot be written.
void write_utterance(const Utterance& utterance, const std::string& stem);

}  // namespace swh::synth
