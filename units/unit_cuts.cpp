// Sound and motion units cut out of an analysed take.
#include "units/unit_cuts.hpp"

#include <algorithm>
#include <cmath>

#include "motion/forward_kinematics.hpp"
#include "prosody/epochs.hpp"
#include "swh/error.hpp"

namespace swh::units {
namespace {

// The clip of [start, end] with `margin` either side, as whole samples or frames of a
// recording of `count` at `rate`: its first index and its length.
std::pair<std::size_t, std::size_t> clip_span(double start_s, double end_s, double margin_s,
                                              double rate, std::size_t count) {
  const double first = std::floor((start_s - margin_s) * rate);
  const double last = std::ceil((end_s + margin_s) * rate);
  const auto begin = static_cast<std::size_t>(std::clamp(first, 0.0, static_cast<double>(count)));
  const auto end = static_cast<std::size_t>(std::clamp(last, 0.0, static_cast<double>(count)));
  return {begin, std::max(begin, end) - begin};
}

// The median f0 of the first (or last) few voiced frames within [start, end]: the voice where
// the phrase begins or ends, steady against a single octave jump.
double f0_at_edge(const prosody::PitchTrack& pitch, double start_s, double end_s, bool at_start) {
  std::vector<double> voiced;
  const auto consider = [&](const prosody::PitchFrame& f) {
    if (f.time_s >= start_s && f.time_s <= end_s && f.f0_hz > 0) voiced.push_back(f.f0_hz);
    return voiced.size() < 3;
  };
  if (at_start) {
    for (const prosody::PitchFrame& f : pitch.frames)
      if (f.time_s >= start_s && !consider(f)) break;
  } else {
    for (auto f = pitch.frames.rbegin(); f != pitch.frames.rend(); ++f)
      if (f->time_s <= end_s && !consider(*f)) break;
  }
  if (voiced.empty()) return 0;
  std::sort(voiced.begin(), voiced.end());
  return voiced[voiced.size() / 2];
}

double rms_db(std::span<const float> samples) {
  double sum = 0;
  for (const float s : samples) sum += static_cast<double>(s) * s;
  const double rms = samples.empty() ? 0 : std::sqrt(sum / static_cast<double>(samples.size()));
  return 20 * std::log10(std::max(rms, 1e-10));
}

unitdb::UnitSkeleton unit_skeleton(const formats::BvhMotion& motion) {
  unitdb::UnitSkeleton skeleton;
  skeleton.channel_count = motion.channel_count;
  for (const formats::BvhJoint& j : motion.joints) {
    unitdb::UnitJoint& joint = skeleton.joints.emplace_back();
    joint.name = j.name;
    joint.parent = j.parent;
    for (int axis = 0; axis < 3; ++axis) joint.offset[axis] = j.offset[axis];
    for (const formats::BvhChannel c : j.channels) {
      if (!joint.channels.empty()) joint.channels += ' ';
      joint.channels += formats::bvh_channel_name(c);
    }
    joint.end_site = j.end_site;
  }
  return skeleton;
}

std::vector<float> joint_positions(const formats::BvhMotion& motion, std::size_t frame) {
  const motion::BvhPose pose = motion::forward_kinematics(motion, frame);
  std::vector<float> out;
  out.reserve(pose.positions.size() * 3);
  for (const Eigen::Vector3d& p : pose.positions)
    for (int axis = 0; axis < 3; ++axis) out.push_back(static_cast<float>(p[axis]));
  return out;
}

}  // namespace

double f0_near(const prosody::PitchTrack& pitch, double time_s) {
  double best = 0, best_distance = 0.025;
  for (const prosody::PitchFrame& f : pitch.frames) {
    const double distance = std::abs(f.time_s - time_s);
    if (f.f0_hz > 0 && distance <= best_distance) {
      best = f.f0_hz;
      best_distance = distance;
    }
  }
  return best;
}

SoundCut cut_sound_unit(const review::TakeAnalysis& a, const store::AlignedPhraseRecord& phrase,
                        std::vector<unitdb::UnitMark> peaks, double margin_s) {
  SoundCut cut;
  unitdb::SoundUnit& u = cut.unit;
  const double rate = a.sample_rate;
  const auto [first, count] =
      clip_span(phrase.start_s, phrase.end_s, margin_s, rate, a.speech.size());
  const double clip_start_s = static_cast<double>(first) / rate;
  cut.samples.assign(a.speech.begin() + static_cast<std::ptrdiff_t>(first),
                     a.speech.begin() + static_cast<std::ptrdiff_t>(first + count));
  u.origin.clip_start_s = clip_start_s;
  u.text = phrase.text;
  u.word_key = unitdb::unit_word_key(phrase.text);
  u.sample_rate = a.sample_rate;
  u.sample_count = static_cast<std::int64_t>(count);
  u.phrase_start_s = phrase.start_s - clip_start_s;
  u.phrase_end_s = phrase.end_s - clip_start_s;
  for (const store::AlignedWordRecord& w : a.words) {
    if (w.phrase == phrase.position)
      u.words.push_back({w.display, w.start_s - clip_start_s, w.end_s - clip_start_s});
  }
  std::sort(peaks.begin(), peaks.end(), [](const unitdb::UnitMark& x, const unitdb::UnitMark& y) {
    return x.time_s < y.time_s;
  });
  for (unitdb::UnitMark& peak : peaks) {
    peak.value = f0_near(a.pitch, peak.time_s);
    peak.time_s -= clip_start_s;
    peak.end_s -= clip_start_s;
  }
  u.peaks = std::move(peaks);
  u.f0_start_hz = f0_at_edge(a.pitch, phrase.start_s, phrase.end_s, true);
  u.f0_end_hz = f0_at_edge(a.pitch, phrase.start_s, phrase.end_s, false);
  const auto [phrase_first, phrase_count] =
      clip_span(phrase.start_s, phrase.end_s, 0, rate, a.speech.size());
  u.loudness_db = rms_db(std::span<const float>(a.speech).subspan(phrase_first, phrase_count));
  const prosody::Epochs epochs =
      prosody::find_epochs(cut.samples, a.sample_rate, a.pitch, clip_start_s);
  u.max_period_s = epochs.max_period_s;
  // Clips are cut from takes, whose length a 32-bit sample count bounds (12 h at 48 kHz).
  for (const std::size_t e : epochs.samples) cut.epochs.push_back(static_cast<std::int32_t>(e));
  u.epoch_count = static_cast<std::int64_t>(cut.epochs.size());
  return cut;
}

MotionCut cut_motion_unit(const review::TakeAnalysis& a, const store::AlignedPhraseRecord& phrase,
                          std::vector<unitdb::UnitMark> marks, double margin_s) {
  if (!a.skeleton || a.skeleton->frame_count == 0) {
    throw Error(Errc::invalid_argument, "take " + a.take.name + " has no skeleton frames to cut",
                ErrorPosition::of(a.take.name), "cut motion units from skeleton takes only");
  }
  const formats::BvhMotion& motion = *a.skeleton;
  MotionCut cut;
  unitdb::MotionUnit& u = cut.unit;
  const double rate = motion.frame_rate();
  const double start_s = a.motion_clock(phrase.start_s), end_s = a.motion_clock(phrase.end_s);
  const auto [first, count] = clip_span(start_s, end_s, margin_s, rate, motion.frame_count);
  const double clip_start_s = static_cast<double>(first) / rate;
  const auto values = std::span<const double>(motion.values)
                          .subspan(first * motion.channel_count, count * motion.channel_count);
  cut.frames.assign(values.begin(), values.end());
  cut.skeleton = unit_skeleton(motion);
  u.origin.clip_start_s = a.motion_time(clip_start_s);
  u.frame_rate = rate;
  u.frame_count = static_cast<std::int64_t>(count);
  u.phrase_start_s = start_s - clip_start_s;
  u.phrase_end_s = end_s - clip_start_s;
  const auto frame_at = [&](double motion_s) {
    const double f = std::round(motion_s * rate);
    return static_cast<std::size_t>(
        std::clamp(f, 0.0, static_cast<double>(motion.frame_count - 1)));
  };
  u.start_positions = joint_positions(motion, frame_at(start_s));
  u.end_positions = joint_positions(motion, frame_at(end_s));
  for (unitdb::UnitMark& mark : marks) {
    const double at_s = a.motion_clock(mark.time_s);
    if (mark.kind == "effort_peak" && a.effort) {
      for (const prosody::HandEffort& hand : a.effort->hands) {
        const bool left = hand.side == prosody::Side::left;
        if ((mark.side == "left") == left && frame_at(at_s) < hand.energy.size())
          mark.value = hand.energy[frame_at(at_s)];
      }
    }
    mark.time_s = at_s - clip_start_s;
    mark.end_s = a.motion_clock(mark.end_s) - clip_start_s;
  }
  const double clip_s = static_cast<double>(count) / rate;
  std::erase_if(marks, [&](const unitdb::UnitMark& m) { return m.end_s < 0 || m.time_s > clip_s; });
  std::sort(marks.begin(), marks.end(), [](const unitdb::UnitMark& x, const unitdb::UnitMark& y) {
    return x.time_s < y.time_s;
  });
  u.marks = std::move(marks);
  return cut;
}

}  // namespace swh::units
