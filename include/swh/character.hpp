// swh's interface for a game: a character opened from the unit database swh built for it, and
// utterances asked of it for an application context. Each utterance comes with its audio, its
// skeleton motion and a timeline of when every phrase, word, pitch peak and gesture phase falls
// (the sync points of BML). Link swh::synth (CMake: find_package(swh)) or `pkg-config swh`.
//
//   swh::Character tutor = swh::Character::open("tutor-units.sqlite");
//   swh::Utterance reply = tutor.say(R"({"type": "action-error", "error-type": "late",
//                                         "error-action": "jump"})");
//   play(reply.audio, reply.sample_rate);           // mono float, -1..1
//   animate(reply.motion_bvh);                       // BVH text on the performer's skeleton
//   for (const swh::TimelinePhrase& p : reply.timeline.phrases) schedule(p.text, p.start_s);
//   reply.write("out/reply");                        // out/reply.wav, .bvh, .json
//
// Everything reports failure as swh::Error (swh/error.hpp): a file that is not a unit database,
// a context no wording of the character's grammar fits (with the conditions that failed).
// A Character is read once and may then be asked from several threads at once.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swh/error.hpp"
#include "swh/gesture_class.hpp"
#include "swh/version.hpp"

namespace swh {

// How units are chosen for each phrase (the paper's section 3.3): the cheapest sequence by
// dynamic programming or A* (the same choice), a low-cost one drawn at random (varied replies),
// or any at random (for comparison).
enum class Selection { dp, astar, sample, random };

struct SayOptions {
  Selection selection = Selection::dp;
  // The wording, when several fit the context, and the draws of sample and random: the same
  // seed gives the same utterance, on any platform.
  std::uint64_t seed = 1;
  // Pitch moved by TD-PSOLA where two recordings meet, the error spread over the sentence.
  bool adjust_pitch = true;
};

struct TimelineWord {
  std::string text;
  double start_s = 0, end_s = 0;
};

// The BML sync points of a phrase's gesture, on the utterance's clock; each is absent when the
// recorded gesture has no such phase.
struct GestureSyncPoints {
  std::optional<double> start, ready, stroke_start, stroke, stroke_end, relax, end;
  std::string side;  // the hand of the stroke: "left", "right", or empty
};

// Where a unit was recorded.
struct RecordedUnit {
  std::int64_t id = 0;  // in the unit database
  std::string take;     // "L003_T02"
  int phrase = 0;       // position in the take's phrases
};

struct TimelinePhrase {
  std::string edge;  // the phrasal network's edge id
  std::string text;
  double start_s = 0, end_s = 0;                    // of its words
  double playback_start_s = 0, playback_end_s = 0;  // its first and last pitch peak
  std::vector<double> pitch_peaks_s;
  std::vector<TimelineWord> words;
  RecordedUnit sound;
  double gain_db = 0, pitch_factor = 1;  // what the splice did to the recording
  RecordedUnit motion;
  std::optional<GestureClass> gesture_class;  // none: not classified
  double delivery_cost = 0;                   // the unit-selection costs of this phrase
  double joints_cost = 0, pitch_cost = 0, outside_cost = 0;  // of its join with the one before
  GestureSyncPoints gesture;
};

struct Timeline {
  std::string context_json;  // the application context it was said for
  double duration_s = 0;
  int sample_rate = 0;    // of the audio
  double frame_rate = 0;  // of the motion
  std::string selection;  // "dp", "astar", "sample", "random"
  double total_cost = 0;
  std::vector<double> blend_centres_s;  // per join of two phrases
  std::vector<bool> bridged;            // per join: played through a contiguous recording
  std::vector<TimelinePhrase> phrases;

  // As `swh synth` writes NAME.json and the viewer and preview read it.
  std::string to_json() const;
};

struct Utterance {
  int sample_rate = 0;
  std::vector<float> audio;  // mono
  std::string motion_bvh;    // the motion as BVH text, on the performer's skeleton
  Timeline timeline;

  // STEM.wav (32-bit float), STEM.bvh and STEM.json; throws swh::Error (io_error).
  void write(const std::string& stem) const;
};

class Character {
 public:
  // Reads the unit database once. Throws swh::Error: not_found, format_error (not a unit
  // database, or a damaged one), unsupported (another schema version: rebuild it).
  static Character open(const std::string& unit_database);

  Character(Character&&) noexcept;
  Character& operator=(Character&&) noexcept;
  ~Character();

  // `context_json`: a JSON object of the context's features, as the grammar's conditions name
  // them. Throws swh::Error: parse_error (not a JSON object), not_found (no wording fits, or no
  // recorded unit for one of its phrases).
  Utterance say(const std::string& context_json, const SayOptions& options = {}) const;

  // The grammar the character was built from, for messages: its file name and SHA-256.
  std::string grammar() const;

 private:
  struct State;
  explicit Character(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace swh
