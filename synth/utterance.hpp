// An utterance realised from its plan (paper, section 3.3.2): the spliced speech, the warped and
// blended motion, and the timeline that says where every phrase, word, chosen unit, pitch peak
// and gesture lies — per gesture the BML sync points (start, ready, strokeStart, stroke,
// strokeEnd, relax, end) so that game engines and BML realizers can use it.
//
//   Realization u = realize(file, library, plan, {});
//   write_utterance(u, "out/utterance");   // utterance.wav, utterance.bvh, utterance.json
#pragma once

#include <span>
#include <string>

#include "swh/character.hpp"
#include "synth/motion_track.hpp"
#include "synth/speech_track.hpp"

namespace swh::synth {

struct RealizeOptions {
  SpliceOptions speech;
  MotionOptions motion;
};

struct Realization {
  SpeechTrack speech;
  MotionTrack motion;
  Timeline timeline;
};

Realization realize(unitdb::UnitDatabase& file, const UnitLibrary& library,
                    const UtterancePlan& plan, const RealizeOptions& options);

// What the game gets of it (swh/character.hpp): the audio, the motion as BVH text, the timeline.
Utterance utterance_of(const Realization& realization);

// Writes STEM.wav (float, the recordings' rate), STEM.bvh and STEM.json. Throws swh::Error
// (io_error) naming the file that cannot be written.
void write_utterance(const Realization& realization, const std::string& stem);

}  // namespace swh::synth
