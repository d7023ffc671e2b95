// Warping and blending the chosen motion units into the utterance's motion.
#include "synth/motion_track.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

#include "motion/forward_kinematics.hpp"
#include "swh/error.hpp"

namespace swh::synth {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

// A skeleton's pose as blending needs it: per joint its local rotation and its position
// channels' values (zero where it has none).
struct Pose {
  std::vector<Eigen::Quaterniond> rotations;
  std::vector<Eigen::Vector3d> positions;
};

std::vector<formats::BvhChannel> rotation_channels(const formats::BvhJoint& j) {
  std::vector<formats::BvhChannel> out;
  for (const formats::BvhChannel c : j.channels)
    if (c == formats::BvhChannel::x_rotation || c == formats::BvhChannel::y_rotation ||
        c == formats::BvhChannel::z_rotation)
      out.push_back(c);
  return out;
}

Pose pose_at_frame(const formats::BvhMotion& m, std::size_t f) {
  Pose pose;
  const std::span<const double> values = m.frame(f);
  for (const formats::BvhJoint& j : m.joints) {
    const std::span<const double> mine = values.subspan(j.first_channel, j.channels.size());
    pose.rotations.push_back(motion::bvh_rotation(j.channels, mine));
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    for (std::size_t c = 0; c < j.channels.size(); ++c) {
      const int axis = static_cast<int>(j.channels[c]);
      if (axis < 3) position[axis] = mine[c];
    }
    pose.positions.push_back(position);
  }
  return pose;
}

Pose mix(const Pose& a, const Pose& b, double w) {
  Pose out = a;
  for (std::size_t j = 0; j < a.rotations.size(); ++j) {
    out.rotations[j] = a.rotations[j].slerp(w, b.rotations[j]);
    out.positions[j] = (1 - w) * a.positions[j] + w * b.positions[j];
  }
  return out;
}

// What takes one pose to another: per joint a rotation applied before its own, and a change of
// its position channels.
struct Displacement {
  std::vector<Eigen::Quaterniond> rotations;
  std::vector<Eigen::Vector3d> positions;
};

Displacement displacement(const Pose& from, const Pose& to) {
  Displacement d;
  for (std::size_t j = 0; j < from.rotations.size(); ++j) {
    d.rotations.push_back(to.rotations[j] * from.rotations[j].inverse());
    d.positions.push_back(to.positions[j] - from.positions[j]);
  }
  return d;
}

// Adds `weight` of a displacement to a pose.
void apply(Pose& pose, const Displacement& d, double weight) {
  if (d.rotations.empty() || weight <= 0) return;
  for (std::size_t j = 0; j < pose.rotations.size(); ++j) {
    pose.rotations[j] =
        Eigen::Quaterniond::Identity().slerp(weight, d.rotations[j]) * pose.rotations[j];
    pose.positions[j] += weight * d.positions[j];
  }
}

// The clip's pose at a time on its own clock, between its frames.
Pose pose_at(const formats::BvhMotion& m, double clip_s) {
  const double f = std::clamp(clip_s * m.frame_rate(), 0.0, static_cast<double>(m.frame_count - 1));
  const auto below = static_cast<std::size_t>(std::floor(f));
  const std::size_t above = std::min(below + 1, m.frame_count - 1);
  return mix(pose_at_frame(m, below), pose_at_frame(m, above), f - static_cast<double>(below));
}

// World positions of the pose's joints (the skeleton's forward kinematics on a pose).
std::vector<Eigen::Vector3d> world(const formats::BvhMotion& m, const Pose& pose) {
  std::vector<Eigen::Vector3d> position(m.joints.size());
  std::vector<Eigen::Quaterniond> orientation(m.joints.size());
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    const Eigen::Vector3d local = m.joints[j].offset + pose.positions[j];
    const int parent = m.joints[j].parent;
    if (parent < 0) {
      position[j] = local;
      orientation[j] = pose.rotations[j];
    } else {
      const auto p = static_cast<std::size_t>(parent);
      position[j] = position[p] + orientation[p] * local;
      orientation[j] = orientation[p] * pose.rotations[j];
    }
  }
  return position;
}

// The feet: joints named as feet or toes, else the skeleton's lowest end sites.
std::vector<std::size_t> feet(const formats::BvhMotion& m) {
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    std::string name = m.joints[j].name;
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (name.find("foot") != std::string::npos || name.find("toe") != std::string::npos)
      out.push_back(j);
  }
  if (!out.empty()) return out;
  const std::vector<Eigen::Vector3d> rest = world(m, pose_at_frame(m, 0));
  for (std::size_t j = 0; j < m.joints.size(); ++j)
    if (m.joints[j].end_site) out.push_back(j);
  std::sort(out.begin(), out.end(),
            [&](std::size_t a, std::size_t b) { return rest[a].y() < rest[b].y(); });
  out.resize(std::min<std::size_t>(out.size(), 2));
  return out;
}

// Euler angles (degrees) in the joint's channel order for a rotation, the equivalent set
// nearest the previous frame's so that the channels do not jump.
std::array<double, 3> euler(const Eigen::Quaterniond& q,
                            const std::vector<formats::BvhChannel>& axes,
                            const std::array<double, 3>& previous) {
  const auto axis = [&](std::size_t i) { return static_cast<Eigen::Index>(axes[i]) - 3; };
  const Eigen::Vector3d e = q.toRotationMatrix().eulerAngles(axis(0), axis(1), axis(2)) * kDegrees;
  std::array<double, 3> best{};
  double best_distance = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& candidate :
       {e, Eigen::Vector3d(e[0] + 180, 180 - e[1], e[2] + 180)}) {
    std::array<double, 3> angles{};
    double distance = 0;
    for (int i = 0; i < 3; ++i) {
      angles[i] = candidate[i] + 360 * std::round((previous[i] - candidate[i]) / 360);
      distance += std::abs(angles[i] - previous[i]);
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = angles;
    }
  }
  return best;
}

}  // namespace

MotionTrack perform_motion(unitdb::UnitDatabase& file, const UnitLibrary& library,
                           const UtterancePlan& plan, const SpeechTrack& speech,
                           const MotionOptions& options) {
  const double overlay_s = library.options().overlay_s;
  MotionTrack out;
  std::vector<formats::BvhMotion> clips;
  std::vector<std::pair<double, double>> peaks;  // first and last effort peaks, on each clip
  for (std::size_t p = 0; p < plan.phrases.size(); ++p) {
    const MotionFeatures& features = library.motions()[plan.phrases[p].motion];
    const unitdb::MotionUnit u = file.motion_unit(features.id);
    clips.push_back(unit_motion(file, u));
    if (p == 0) {
      out.bvh = clips.front();
      for (const formats::BvhJoint& j : out.bvh.joints) {
        const std::size_t axes = rotation_channels(j).size();
        if (axes != 0 && axes != 3)
          throw Error(Errc::unsupported,
                      "joint " + j.name + " rotates about " + std::to_string(axes) +
                          " axes; blending needs 0 or 3",
                      ErrorPosition::of(file.path()), "export the skeleton with three rotations");
      }
    } else if (clips.back().channel_count != out.bvh.channel_count ||
               u.frame_rate != out.units.front().frame_rate) {
      throw Error(Errc::unsupported, "the chosen motions are on different skeletons or rates",
                  ErrorPosition::of(file.path()), "record a character on one skeleton");
    }
    peaks.push_back({features.first_peak_s, features.last_peak_s});
    out.units.push_back(u);
  }
  const std::size_t n = clips.size();
  const double rate = out.units.front().frame_rate;
  for (std::size_t p = 0; p + 1 < n; ++p) {
    out.blend_centres_s.push_back(speech.phrases[p + 1].join_before_s);
    out.bridged.push_back(
        library.contiguous_motions(plan.phrases[p].motion, plan.phrases[p + 1].motion));
  }
  // A time on clip q's clock on clip p's, for clips of one recording.
  const auto on_clip = [&](std::size_t q, double t, std::size_t p) {
    return t + out.units[q].origin.clip_start_s - out.units[p].origin.clip_start_s;
  };
  for (std::size_t p = 0; p < n; ++p) {
    const unitdb::MotionUnit& u = out.units[p];
    const SpokenPhrase& s = speech.phrases[p];
    const auto [first, last] = peaks[p];
    double from_start = u.phrase_start_s, to_start = s.start_s;
    double from_end = u.phrase_end_s, to_end = s.end_s;
    if (p > 0 && out.bridged[p - 1]) {
      // The recording bridges the gap: from the previous phrase's last peak, played through.
      from_start = on_clip(p - 1, peaks[p - 1].second, p);
      to_start = speech.phrases[p - 1].last_peak_s;
    } else if (p == 0) {
      // The utterance's start is a playback window too: never faster than the limit.
      to_start = std::min(to_start, s.first_peak_s - (first - from_start) / options.max_speedup);
    }
    if (p + 1 < n && out.bridged[p]) {
      from_end = on_clip(p + 1, peaks[p + 1].first, p);
      to_end = speech.phrases[p + 1].first_peak_s;
    } else if (p + 1 == n) {
      to_end = std::max(to_end, s.last_peak_s + (from_end - last) / options.max_speedup);
    }
    out.silence_before_s = std::max(out.silence_before_s, -to_start);
    out.silence_after_s = std::max(out.silence_after_s, to_end - speech.duration_s());
    out.warps.push_back(phrase_warp(from_start, first, last, from_end, to_start, s.first_peak_s,
                                    s.last_peak_s, to_end));
  }

  // Each clip after the first is moved on the floor so that the planted foot stays put; a
  // clip that continues the recording of the one before keeps its place.
  const std::vector<std::size_t> foot = feet(out.bvh);
  std::vector<Eigen::Vector3d> shift(n, Eigen::Vector3d::Zero());
  for (std::size_t p = 0; p + 1 < n; ++p) {
    if (out.bridged[p]) {
      shift[p + 1] = shift[p];
      continue;
    }
    const double c = out.blend_centres_s[p];
    Pose a = pose_at(clips[p], out.warps[p].to_source(c));
    Pose b = pose_at(clips[p + 1], out.warps[p + 1].to_source(c));
    a.positions[0] += shift[p];
    const std::vector<Eigen::Vector3d> wa = world(out.bvh, a), wb = world(out.bvh, b);
    Eigen::Vector3d delta = wa[0] - wb[0];
    if (!foot.empty()) {
      const std::size_t planted =
          *std::min_element(foot.begin(), foot.end(),
                            [&](std::size_t x, std::size_t y) { return wa[x].y() < wa[y].y(); });
      delta = wa[planted] - wb[planted];
    }
    delta.y() = 0;
    shift[p + 1] = delta;
  }

  const auto clip_pose = [&](std::size_t q, double t) {
    Pose pose = pose_at(clips[q], out.warps[q].to_source(t));
    pose.positions[0] += shift[q];
    return pose;
  };
  // Each blended join, after Witkin & Popović: the blending window runs from the first
  // phrase's last peak to the next one's first; an overlay window sits on the speech join. The
  // first clip is warped towards a target — the two clips' poses interpolated — at the overlay's
  // end, the second from one at its start, each displacement growing smoothly across its part
  // of the blending window; within the overlay the two warped clips are interpolated. So the
  // change of pose is spread over the whole window while each clip keeps its own movement.
  struct Join {
    double window_start = 0, overlay_start = 0, overlay_end = 0, window_end = 0;
    Displacement into_target, from_target;
  };
  std::vector<Join> joins(n > 0 ? n - 1 : 0);
  for (std::size_t j = 0; j + 1 < n; ++j) {
    if (out.bridged[j]) continue;
    Join& join = joins[j];
    const double c = out.blend_centres_s[j];
    join.window_start = std::min(speech.phrases[j].last_peak_s, c - overlay_s / 2);
    join.window_end = std::max(speech.phrases[j + 1].first_peak_s, c + overlay_s / 2);
    join.overlay_start = std::max(join.window_start, c - overlay_s / 2);
    join.overlay_end = std::min(join.window_end, c + overlay_s / 2);
    const Pose end_a = clip_pose(j, join.overlay_end), end_b = clip_pose(j + 1, join.overlay_end);
    join.into_target = displacement(end_a, mix(end_a, end_b, 0.5));
    const Pose start_a = clip_pose(j, join.overlay_start),
               start_b = clip_pose(j + 1, join.overlay_start);
    join.from_target = displacement(start_b, mix(start_a, start_b, 0.5));
  }
  const auto smoothstep = [](double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3 - 2 * x);
  };
  // Clip q's pose at t with the displacements of the joins around it.
  const auto warped_pose = [&](std::size_t q, double t) {
    Pose pose = clip_pose(q, t);
    if (q > 0 && !out.bridged[q - 1]) {
      const Join& before = joins[q - 1];
      if (t < before.window_end)
        apply(pose, before.from_target,
              1 - smoothstep((t - before.overlay_start) /
                             std::max(1e-9, before.window_end - before.overlay_start)));
    }
    if (q + 1 < n && !out.bridged[q]) {
      const Join& after = joins[q];
      if (t > after.window_start)
        apply(pose, after.into_target,
              smoothstep((t - after.window_start) /
                         std::max(1e-9, after.overlay_end - after.window_start)));
    }
    return pose;
  };

  const auto frames = static_cast<std::size_t>(std::ceil(speech.duration_s() * rate));
  out.bvh.frame_time_s = 1.0 / rate;
  out.bvh.frame_count = frames;
  out.bvh.values.assign(frames * out.bvh.channel_count, 0);
  std::vector<std::array<double, 3>> previous(out.bvh.joints.size(), {0, 0, 0});
  std::vector<std::vector<formats::BvhChannel>> axes_of;
  for (const formats::BvhJoint& joint : out.bvh.joints) axes_of.push_back(rotation_channels(joint));
  for (std::size_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / rate;
    std::size_t p = 0;  // the phrase whose clip plays at t
    while (p + 1 < n && t >= (out.bridged[p] ? out.blend_centres_s[p] : joins[p].overlay_end)) ++p;
    Pose pose = warped_pose(p, t);
    if (p + 1 < n && !out.bridged[p] && t > joins[p].overlay_start) {
      const Join& join = joins[p];
      pose = mix(pose, warped_pose(p + 1, t),
                 smoothstep((t - join.overlay_start) /
                            std::max(1e-9, join.overlay_end - join.overlay_start)));
    }
    const std::span<double> values(out.bvh.values.data() + f * out.bvh.channel_count,
                                   out.bvh.channel_count);
    for (std::size_t j = 0; j < out.bvh.joints.size(); ++j) {
      const formats::BvhJoint& joint = out.bvh.joints[j];
      const std::vector<formats::BvhChannel>& axes = axes_of[j];
      std::array<double, 3> angles{};
      if (axes.size() == 3) {
        angles = euler(pose.rotations[j], axes, previous[j]);
        previous[j] = angles;
      }
      std::size_t r = 0;
      for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        const int axis = static_cast<int>(joint.channels[c]);
        values[joint.first_channel + c] = axis < 3 ? pose.positions[j][axis] : angles[r++];
      }
    }
  }
  return out;
}

}  // namespace swh::synth
