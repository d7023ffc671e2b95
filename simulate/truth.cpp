// truth.json: one writer, one reader, the same keys both ways.
#include "simulate/truth.hpp"

#include "core/file.hpp"
#include "core/json_text.hpp"
#include "swh/error.hpp"

namespace swh::simulate {
void write_truth(const std::string& path, const TakeTruth& t) {
  nlohmann::json words = nlohmann::json::array(), phones = nlohmann::json::array(),
                 phrases = nlohmann::json::array(), gestures = nlohmann::json::array(),
                 streams = nlohmann::json::object();
  for (const TruthWord& w : t.words) {
    words.push_back({{"text", w.text},
                     {"start_s", w.start_s},
                     {"end_s", w.end_s},
                     {"phrase", w.phrase},
                     {"accented", w.accented}});
  }
  for (const TruthPhone& p : t.phones)
    phones.push_back(
        {{"phone", p.phone}, {"start_s", p.start_s}, {"end_s", p.end_s}, {"word", p.word}});
  for (const TruthPhrase& p : t.phrases) {
    phrases.push_back({{"edge", p.edge},
                       {"text", p.text},
                       {"start_s", p.start_s},
                       {"end_s", p.end_s},
                       {"accent_word", p.accent_word},
                       {"accent_time_s", p.accent_time_s}});
  }
  for (const GestureTruth& g : t.gestures) {
    nlohmann::json phases = nlohmann::json::object();
    for (const auto& [name, start_s, end_s] : g.phases()) phases[name] = {start_s, end_s};
    gestures.push_back({{"phrase", g.phrase},
                        {"class", g.gesture_class},
                        {"key", g.key},
                        {"arm", g.arm},
                        {"phases", phases},
                        {"stroke_peak_s", g.stroke_peak_s},
                        {"jitter_s", g.jitter_s}});
  }
  for (const auto& [kind, s] : t.streams) {
    nlohmann::json stream = s.facts;
    stream["file"] = s.file;
    stream["offset_s"] = s.offset_s;
    stream["drift"] = s.drift;
    streams[std::string(kStreamKindNames[kind])] = stream;
  }
  const nlohmann::json truth = {{"take", t.take},
                                {"line", t.line},
                                {"line_id", t.line_id},
                                {"take_number", t.take_number},
                                {"text", t.text},
                                {"synthetic", t.synthetic},
                                {"speech_style",
                                 {{"words_per_minute", t.speech_style.words_per_minute},
                                  {"pitch", t.speech_style.pitch},
                                  {"range", t.speech_style.range},
                                  {"break_ms", t.speech_style.break_ms}}},
                                {"timecode",
                                 {{"start", t.start_timecode},
                                  {"rate", t.timecode_rate},
                                  {"samples_since_midnight", t.samples_since_midnight}}},
                                {"streams", streams},
                                {"words", words},
                                {"phones", phones},
                                {"phrases", phrases},
                                {"gestures", gestures}};
  write_file(path, json_text(truth, 2) + "\n");
}

TakeTruth read_truth(const std::string& path) {
  const std::string text = read_file(path);
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    TakeTruth t;
    t.take = j.at("take").get<std::string>();
    t.line = j.at("line").get<int>();
    t.line_id = j.at("line_id").get<std::string>();
    t.take_number = j.at("take_number").get<int>();
    t.text = j.at("text").get<std::string>();
    t.synthetic = j.at("synthetic").get<std::string>();
    const nlohmann::json& style = j.at("speech_style");
    t.speech_style = {style.at("words_per_minute").get<int>(), style.at("pitch").get<int>(),
                      style.at("range").get<int>(), style.at("break_ms").get<int>()};
    const nlohmann::json& timecode = j.at("timecode");
    t.start_timecode = timecode.at("start").get<std::string>();
    t.timecode_rate = timecode.at("rate").get<std::string>();
    t.samples_since_midnight = timecode.at("samples_since_midnight").get<std::int64_t>();
    for (const auto& [name, s] : j.at("streams").items()) {
      TruthStream stream;
      stream.file = s.at("file").get<std::string>();
      stream.offset_s = s.at("offset_s").get<double>();
      stream.drift = s.at("drift").get<double>();
      stream.facts = s;
      for (const char* key : {"file", "offset_s", "drift"}) stream.facts.erase(key);
      t.streams[kStreamKindNames.parse(name, ErrorPosition::of(path))] = std::move(stream);
    }
    for (const nlohmann::json& w : j.at("words")) {
      t.words.push_back({w.at("text").get<std::string>(), w.at("start_s").get<double>(),
                         w.at("end_s").get<double>(), w.at("phrase").get<int>(),
                         w.at("accented").get<bool>()});
    }
    for (const nlohmann::json& p : j.at("phones")) {
      t.phones.push_back({p.at("phone").get<std::string>(), p.at("start_s").get<double>(),
                          p.at("end_s").get<double>(), p.at("word").get<int>()});
    }
    for (const nlohmann::json& p : j.at("phrases")) {
      t.phrases.push_back({p.at("edge").get<std::string>(), p.at("text").get<std::string>(),
                           p.at("start_s").get<double>(), p.at("end_s").get<double>(),
                           p.at("accent_word").get<int>(), p.at("accent_time_s").get<double>()});
    }
    for (const nlohmann::json& g : j.value("gestures", nlohmann::json::array())) {
      GestureTruth gesture;
      gesture.phrase = g.at("phrase").get<int>();
      gesture.gesture_class =
          kGestureClassNames.parse(g.at("class").get<std::string>(), ErrorPosition::of(path));
      gesture.key = g.at("key").get<std::string>();
      gesture.arm = g.at("arm").get<std::string>();
      const nlohmann::json& phases = g.at("phases");
      gesture.preparation_start_s = phases.at("preparation").at(0).get<double>();
      gesture.stroke_start_s = phases.at("stroke").at(0).get<double>();
      gesture.stroke_end_s = phases.at("stroke").at(1).get<double>();
      gesture.hold_end_s = phases.at("hold").at(1).get<double>();
      gesture.retraction_end_s = phases.at("retraction").at(1).get<double>();
      gesture.stroke_peak_s = g.at("stroke_peak_s").get<double>();
      gesture.jitter_s = g.at("jitter_s").get<double>();
      t.gestures.push_back(std::move(gesture));
    }
    return t;
  } catch (const nlohmann::json::exception& e) {
    throw Error(Errc::parse_error, std::string("not a simulator's truth file: ") + e.what(),
                ErrorPosition::of(path), "give the truth.json that `swh simulate` wrote");
  }
}

}  // namespace swh::simulate
