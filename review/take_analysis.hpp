// Everything swh measures of one stored take for its analysts, on the take's clock (seconds
// from the first sample of its audio recorder): the speech, its pitch and intensity, the
// current alignment (words, phones, phrases), and the hands' effort from its motion (the
// skeleton if there is one or was solved from the markers, else the markers), placed by the motion
// stream's sync.
//
//   TakeAnalysis a = analyse_take(store, take);
//   a.pitch.frames[i].f0_hz;  a.effort->hands[0].energy[f];  a.motion_time(f)
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "formats/bvh.hpp"
#include "prosody/effort.hpp"
#include "prosody/intensity.hpp"
#include "prosody/pitch.hpp"
#include "store/catalog.hpp"
#include "store/store.hpp"

namespace swh::review {

struct TakeAnalysis {
  store::TakeRecord take;
  store::StreamRecord audio;
  std::string audio_path;     // the stored object, read-only
  std::vector<float> speech;  // mono, the recorder's first channel that is not LTC
  int sample_rate = 0;
  prosody::PitchTrack pitch;
  prosody::IntensityTrack intensity;

  std::optional<store::AlignmentRecord> alignment;  // none when the take is not aligned
  std::vector<store::AlignedWordRecord> words;
  std::vector<store::AlignedPhoneRecord> phones;
  std::vector<store::AlignedPhraseRecord> phrases;

  std::optional<store::StreamRecord> motion;  // the stream the effort was measured on
  std::string motion_path;                    // its stored object
  std::optional<prosody::Effort> effort;
  std::optional<formats::BvhMotion> skeleton;  // the motion stream's frames, when it is a skeleton
  // When the motion stream is markers and a skeleton was solved from them (`swh solve`): that
  // skeleton is `skeleton` and `motion_path`, placed by the markers' sync.
  std::optional<store::SolvedMotionRecord> solved;
  double motion_offset_s = 0, motion_drift = 0;  // its placement on the take's clock

  std::vector<std::string> notes;  // what could not be measured, and why

  double duration_s() const {
    return static_cast<double>(speech.size()) / std::max(1, sample_rate);
  }

  // A time on the motion's own clock (seconds from its first frame) on the take's clock.
  double motion_time(double motion_s) const {
    return motion_offset_s + motion_s / (1 + motion_drift);
  }
  // And back: a time on the take's clock on the motion's own.
  double motion_clock(double take_s) const {
    return (take_s - motion_offset_s) * (1 + motion_drift);
  }
  double frame_time(std::size_t frame) const {
    return motion_time(static_cast<double>(frame) / effort->rate_hz);
  }
};

// A take's speech alone: its reference audio stream, the stored object, and the recorder's first
// channel that is not LTC. Throws swh::Error: not_found (no audio stream, its object missing),
// format_error.
struct TakeSound {
  store::StreamRecord audio;
  std::string path;
  std::vector<float> speech;
  int sample_rate = 0;
};
TakeSound read_take_sound(store::Store& store, const store::TakeRecord& take);
TakeSound read_take_sound(store::Store& store, const store::TakeRecord& take,
                          const std::vector<store::StreamRecord>& streams);

// Throws swh::Error: not_found when the catalog lists a stream whose object is missing,
// format_error for damaged media, and as prosody's analyses do.
TakeAnalysis analyse_take(store::Store& store, const store::TakeRecord& take);

}  // namespace swh::review
