// Cutting one recorded phrase out of an analysed take as a sound unit and as a motion unit,
// with the marks analysts confirmed about it, on the unit clip's own clock
// (unitdb/unit_database.hpp).
//
//   SoundCut s = cut_sound_unit(analysis, phrase, peaks, 0.1);
//   MotionCut m = cut_motion_unit(analysis, phrase, marks, 1.0);
#pragma once

#include <vector>

#include "review/take_analysis.hpp"
#include "unitdb/unit_database.hpp"

namespace swh::units {

struct SoundCut {
  unitdb::SoundUnit unit;
  std::vector<float> samples;
  std::vector<std::int32_t> epochs;  // in `samples`
};

// `peaks` on the take's clock; each gets the f0 found there. The clip spans the phrase and
// `margin_s` either side, within the recording; its epochs are found in the take's pitch track.
SoundCut cut_sound_unit(const review::TakeAnalysis& analysis,
                        const store::AlignedPhraseRecord& phrase,
                        std::vector<unitdb::UnitMark> peaks, double margin_s);

struct MotionCut {
  unitdb::MotionUnit unit;
  unitdb::UnitSkeleton skeleton;
  std::vector<float> frames;
};

// Needs analysis.skeleton. `marks` on the take's clock; effort peaks get the hand's energy
// there; marks wholly outside the clip are dropped. The clip spans the phrase and `margin_s`
// either side, within the recording.
MotionCut cut_motion_unit(const review::TakeAnalysis& analysis,
                          const store::AlignedPhraseRecord& phrase,
                          std::vector<unitdb::UnitMark> marks, double margin_s);

// The voice's f0 at a time: the voiced frame nearest to it within 25 ms, else 0.
double f0_near(const prosody::PitchTrack& pitch, double time_s);

}  // namespace swh::units
