// Realising a planned utterance and writing it out.
#include "synth/utterance.hpp"

#include "core/file.hpp"
#include "core/json_text.hpp"
#include "formats/audio.hpp"
#include "formats/bvh.hpp"
#include "swh/error.hpp"

namespace swh::synth {
namespace {

// The BML sync points of the gesture a motion unit carries, on the utterance's clock: its
// phases' boundaries and its stroke's peak through the phrase's warp.
GestureSyncPoints gesture_sync_points(const unitdb::MotionUnit& unit, const TimeWarp& warp) {
  GestureSyncPoints gesture;
  const auto at = [&](double clip_s) { return warp.to_target(clip_s); };
  for (const unitdb::UnitMark& m : unit.marks) {
    if (m.kind == "effort_peak" && !gesture.stroke) {
      gesture.stroke = at(m.time_s);
      gesture.side = m.side;
    }
    if (m.kind != "phase") continue;
    if (m.label == "preparation") {
      gesture.start = at(m.time_s);
      gesture.ready = at(m.end_s);
    } else if (m.label == "stroke") {
      gesture.stroke_start = at(m.time_s);
      gesture.stroke_end = at(m.end_s);
    } else if (m.label == "retraction") {
      gesture.relax = at(m.time_s);
      gesture.end = at(m.end_s);
    }
  }
  return gesture;
}

}  // namespace

Realization realize(unitdb::UnitDatabase& file, const UnitLibrary& library,
                    const UtterancePlan& plan, const RealizeOptions& options) {
  Realization u;
  u.speech = splice_speech(file, library, plan, options.speech);
  u.motion = perform_motion(file, library, plan, u.speech, options.motion);
  if (u.motion.silence_before_s > 0 || u.motion.silence_after_s > 0) {
    add_silence(u.speech, u.motion.silence_before_s, u.motion.silence_after_s);
    u.motion = perform_motion(file, library, plan, u.speech, options.motion);
  }
  Timeline& timeline = u.timeline;
  timeline.context_json = json_text(plan.context);
  timeline.duration_s = u.speech.duration_s();
  timeline.sample_rate = u.speech.sample_rate;
  timeline.frame_rate = u.motion.bvh.frame_rate();
  timeline.selection = plan.strategy;
  timeline.total_cost = plan.total;
  timeline.blend_centres_s = u.motion.blend_centres_s;
  timeline.bridged = u.motion.bridged;
  for (std::size_t p = 0; p < plan.phrases.size(); ++p) {
    const PlannedPhrase& planned = plan.phrases[p];
    const SpokenPhrase& spoken = u.speech.phrases[p];
    const SoundFeatures& sound = library.sounds()[planned.sound];
    const MotionFeatures& motion = library.motions()[planned.motion];
    TimelinePhrase phrase;
    phrase.edge = planned.edge_id;
    phrase.text = planned.text;
    phrase.start_s = spoken.start_s;
    phrase.end_s = spoken.end_s;
    phrase.playback_start_s = spoken.first_peak_s;
    phrase.playback_end_s = spoken.last_peak_s;
    phrase.pitch_peaks_s = spoken.peaks_s;
    for (const unitdb::UnitWord& w : spoken.words)
      phrase.words.push_back({w.text, w.start_s, w.end_s});
    phrase.sound = {sound.id, sound.origin.take, sound.origin.phrase};
    phrase.gain_db = spoken.gain_db;
    phrase.pitch_factor = spoken.pitch_factor;
    phrase.motion = {motion.id, motion.origin.take, motion.origin.phrase};
    phrase.gesture_class = motion.gesture_class;
    phrase.delivery_cost = planned.delivery;
    phrase.joints_cost = planned.splice.joints;
    phrase.pitch_cost = planned.splice.pitch;
    phrase.outside_cost = planned.splice.outside;
    phrase.gesture = gesture_sync_points(u.motion.units[p], u.motion.warps[p]);
    timeline.phrases.push_back(std::move(phrase));
  }
  return u;
}

Utterance utterance_of(const Realization& r) {
  Utterance out;
  out.sample_rate = r.speech.sample_rate;
  out.audio = r.speech.samples;
  out.motion_bvh = formats::write_bvh(r.motion.bvh);
  out.timeline = r.timeline;
  return out;
}

void write_utterance(const Realization& r, const std::string& stem) {
  utterance_of(r).write(stem);
}

}  // namespace swh::synth

namespace swh {

void Utterance::write(const std::string& stem) const {
  formats::write_broadcast_wav(stem + ".wav", audio,
                               formats::BroadcastWavOptions::float32(sample_rate));
  write_file(stem + ".bvh", motion_bvh);
  write_file(stem + ".json", timeline.to_json());
}

}  // namespace swh
