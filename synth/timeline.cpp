// The timeline's JSON, as `swh synth` writes NAME.json and the viewer and preview read it: one
// object per phrase with its words, units, costs and the BML sync points of its gesture.
#include <nlohmann/json.hpp>

#include "swh/character.hpp"

#include "core/json_text.hpp"

namespace swh {
namespace {

nlohmann::json gesture_json(const GestureSyncPoints& g) {
  nlohmann::json out = nlohmann::json::object();
  const std::pair<const char*, const std::optional<double>*> points[] = {
      {"start", &g.start},   {"ready", &g.ready},          {"strokeStart", &g.stroke_start},
      {"stroke", &g.stroke}, {"strokeEnd", &g.stroke_end}, {"relax", &g.relax},
      {"end", &g.end}};
  for (const auto& [name, value] : points)
    if (*value) out[name] = **value;
  if (g.stroke) out["side"] = g.side;
  return out;
}

nlohmann::json unit_json(const RecordedUnit& unit) {
  return {{"id", unit.id}, {"take", unit.take}, {"phrase", unit.phrase}};
}

}  // namespace

std::string Timeline::to_json() const {
  nlohmann::json phrase_list = nlohmann::json::array();
  for (const TimelinePhrase& p : phrases) {
    nlohmann::json words = nlohmann::json::array();
    for (const TimelineWord& w : p.words)
      words.push_back({{"text", w.text}, {"start_s", w.start_s}, {"end_s", w.end_s}});
    nlohmann::json sound = unit_json(p.sound), motion = unit_json(p.motion);
    sound["gain_db"] = p.gain_db;
    sound["pitch_factor"] = p.pitch_factor;
    motion["class"] = gesture_class_name(p.gesture_class);
    phrase_list.push_back(
        {{"edge", p.edge},
         {"text", p.text},
         {"start_s", p.start_s},
         {"end_s", p.end_s},
         {"playback_window_s", {p.playback_start_s, p.playback_end_s}},
         {"pitch_peaks_s", p.pitch_peaks_s},
         {"words", words},
         {"sound", sound},
         {"motion", motion},
         {"costs",
          {{"delivery", p.delivery_cost},
           {"splice",
            {{"joints", p.joints_cost}, {"pitch", p.pitch_cost}, {"outside", p.outside_cost}}}}},
         {"gesture", gesture_json(p.gesture)}});
  }
  const nlohmann::json timeline = {
      {"context", nlohmann::json::parse(context_json.empty() ? "null" : context_json)},
      {"duration_s", duration_s},
      {"sample_rate", sample_rate},
      {"frame_rate", frame_rate},
      {"strategy", selection},
      {"total_cost", total_cost},
      {"blend_centres_s", blend_centres_s},
      {"bridged", bridged},
      {"phrases", phrase_list}};
  return json_text(timeline, 2) + "\n";
}

}  // namespace swh
