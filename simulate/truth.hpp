// What the simulator knows of a take it performed, as each take's truth.json holds it: the words,
// phones and phrases spoken with their times, the gestures made, the timecode, and where each
// stream lies on the take's clock. Times are seconds from the take's first audio sample. One
// writer (the simulator) and one reader (everything that scores against the truth).
//
//   TakeTruth truth = read_truth("day1/S01_L001_T01/truth.json");
//   truth.phrases[0].accent_time_s; truth.streams.at(StreamKind::video).offset_s
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/stream_kind.hpp"
#include "simulate/motion.hpp"
#include "simulate/speech.hpp"

namespace swh::simulate {

struct TruthWord {
  std::string text;
  double start_s = 0, end_s = 0;
  int phrase = 0;
  bool accented = false;
};

struct TruthPhone {
  std::string phone;
  double start_s = 0, end_s = 0;
  int word = 0;
};

struct TruthPhrase {
  std::string edge, text;  // the network edge spoken
  double start_s = 0, end_s = 0;
  int accent_word = 0;  // index into the words
  double accent_time_s = 0;
};

struct TruthStream {
  std::string file;     // in the take's folder
  double offset_s = 0;  // where its first sample or frame lies on the take's clock
  double drift = 0;     // how fast its clock runs against the recorder's (1e-6: 1 ppm)
  nlohmann::json facts = nlohmann::json::object();  // what else the simulator made it with
};

struct TakeTruth {
  std::string take;  // "L001_T01"
  int line = 0, take_number = 0;
  std::string line_id, text;
  std::string synthetic;  // what in it is synthetic
  SpeechStyle speech_style;
  std::string start_timecode, timecode_rate;
  std::int64_t samples_since_midnight = 0;
  std::map<StreamKind, TruthStream> streams;
  std::vector<TruthWord> words;
  std::vector<TruthPhone> phones;
  std::vector<TruthPhrase> phrases;
  std::vector<GestureTruth> gestures;  // one per phrase, unless both arms were still busy
};

void write_truth(const std::string& path, const TakeTruth& truth);
// Throws swh::Error: not_found, parse_error (not a truth file `swh simulate` wrote, saying what
// is wrong).
TakeTruth read_truth(const std::string& path);

}  // namespace swh::simulate
