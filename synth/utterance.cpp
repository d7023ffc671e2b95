// Realising a planned utterance and writing it out.
#include "synth/utterance.hpp"

#include "core/error.hpp"
#include "core/file.hpp"
#include "formats/audio.hpp"
#include "formats/bvh.hpp"

namespace swh::synth {
namespace {

// The BML sync points of the gesture a motion unit carries, on the utterance's clock: its
// phases' boundaries and its stroke's peak through the phrase's warp.
nlohmann::json gesture_sync_points(const unitdb::MotionUnit& unit, const TimeWarp& warp) {
  nlohmann::json gesture = nlohmann::json::object();
  const auto at = [&](double clip_s) { return warp.to_target(clip_s); };
  for (const unitdb::UnitMark& m : unit.marks) {
    if (m.kind == "effort_peak" && !gesture.contains("stroke")) {
      gesture["stroke"] = at(m.time_s);
      gesture["side"] = m.side;
    }
    if (m.kind != "phase") continue;
    if (m.label == "preparation") {
      gesture["start"] = at(m.time_s);
      gesture["ready"] = at(m.end_s);
    } else if (m.label == "stroke") {
      gesture["strokeStart"] = at(m.time_s);
      gesture["strokeEnd"] = at(m.end_s);
    } else if (m.label == "retraction") {
      gesture["relax"] = at(m.time_s);
      gesture["end"] = at(m.end_s);
    }
  }
  return gesture;
}

}  // namespace

Utterance realize(unitdb::UnitDatabase& file, const UnitLibrary& library, const UtterancePlan& plan,
                  const RealizeOptions& options) {
  Utterance u;
  u.speech = splice_speech(file, library, plan, options.speech);
  u.motion = perform_motion(file, library, plan, u.speech, options.motion);
  if (u.motion.silence_before_s > 0 || u.motion.silence_after_s > 0) {
    add_silence(u.speech, u.motion.silence_before_s, u.motion.silence_after_s);
    u.motion = perform_motion(file, library, plan, u.speech, options.motion);
  }
  nlohmann::json phrases = nlohmann::json::array();
  for (std::size_t p = 0; p < plan.phrases.size(); ++p) {
    const PlannedPhrase& planned = plan.phrases[p];
    const SpokenPhrase& spoken = u.speech.phrases[p];
    const SoundFeatures& sound = library.sounds()[planned.sound];
    const MotionFeatures& motion = library.motions()[planned.motion];
    nlohmann::json words = nlohmann::json::array();
    for (const unitdb::UnitWord& w : spoken.words)
      words.push_back({{"text", w.text}, {"start_s", w.start_s}, {"end_s", w.end_s}});
    phrases.push_back({{"edge", planned.edge_id},
                       {"text", planned.text},
                       {"start_s", spoken.start_s},
                       {"end_s", spoken.end_s},
                       {"playback_window_s", {spoken.first_peak_s, spoken.last_peak_s}},
                       {"pitch_peaks_s", spoken.peaks_s},
                       {"words", words},
                       {"sound",
                        {{"id", sound.id},
                         {"take", sound.origin.take},
                         {"phrase", sound.origin.phrase},
                         {"gain_db", spoken.gain_db},
                         {"pitch_factor", spoken.pitch_factor}}},
                       {"motion",
                        {{"id", motion.id},
                         {"take", motion.origin.take},
                         {"phrase", motion.origin.phrase},
                         {"class", motion.gesture_class}}},
                       {"costs",
                        {{"delivery", planned.delivery},
                         {"splice",
                          {{"joints", planned.splice.joints},
                           {"pitch", planned.splice.pitch},
                           {"outside", planned.splice.outside}}}}},
                       {"gesture", gesture_sync_points(u.motion.units[p], u.motion.warps[p])}});
  }
  u.timeline = {{"context", plan.context},
                {"duration_s", u.speech.duration_s()},
                {"sample_rate", u.speech.sample_rate},
                {"frame_rate", u.motion.bvh.frame_rate()},
                {"strategy", plan.strategy},
                {"total_cost", plan.total},
                {"blend_centres_s", u.motion.blend_centres_s},
                {"bridged", u.motion.bridged},
                {"phrases", phrases}};
  return u;
}

void write_utterance(const Utterance& u, const std::string& stem) {
  formats::write_broadcast_wav(stem + ".wav", u.speech.samples,
                               formats::BroadcastWavOptions::float32(u.speech.sample_rate));
  formats::write_bvh_file(u.motion.bvh, stem + ".bvh");
  write_file(stem + ".json", u.timeline.dump(2) + "\n");
}

}  // namespace swh::synth
