// Idle sway and phrase gestures composed on a captured standing pose.
#include "simulate/motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "core/sha256.hpp"
#include "swh/error.hpp"

namespace swh::simulate {
namespace {

constexpr double kArmsDown_deg = 70;

// Minimum-jerk position from 0 to 1 over u in [0, 1]: its speed peaks at u = 0.5.
double minimum_jerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 - 15 * u + 6 * u * u);
}

// How far the arm is raised (0 rest, 1 the gesture's apex) at time t.
double gesture_profile(const GestureTruth& g, double t) {
  constexpr double kReady = 0.35;  // raised at the end of the preparation
  if (t <= g.preparation_start_s || t >= g.retraction_end_s) return 0;
  if (t < g.stroke_start_s)
    return kReady *
           minimum_jerk((t - g.preparation_start_s) / (g.stroke_start_s - g.preparation_start_s));
  if (t < g.stroke_end_s)
    return kReady + (1 - kReady) *
                        minimum_jerk((t - g.stroke_start_s) / (g.stroke_end_s - g.stroke_start_s));
  if (t < g.hold_end_s) return 1;
  return 1 - minimum_jerk((t - g.hold_end_s) / (g.retraction_end_s - g.hold_end_s));
}

// A number in [0, 1) from a text, so that the same content (or function) moves the same way in
// every take that says it.
double unit_hash(const std::string& text, int salt) {
  std::string digest = sha256_hex(text + "#" + std::to_string(salt));
  return static_cast<double>(std::stoull(digest.substr(0, 12), nullptr, 16)) /
         static_cast<double>(1ULL << 48);
}

int rotation_channel(const formats::BvhJoint& joint, formats::BvhChannel axis) {
  for (std::size_t c = 0; c < joint.channels.size(); ++c) {
    if (joint.channels[c] == axis) return static_cast<int>(joint.first_channel + c);
  }
  return -1;
}

}  // namespace

SimulatedMotion perform_gestures(const formats::BvhMotion& skeleton, double duration_s,
                                 const std::vector<PhraseCue>& phrases, std::uint64_t seed,
                                 double first_frame_s) {
  if (skeleton.frame_count == 0)
    throw Error(Errc::invalid_argument, "the skeleton has no frame to take its standing pose from");
  const char* needed[] = {"Hips", "RightArm", "RightForeArm", "LeftArm", "LeftForeArm"};
  for (const char* name : needed) {
    if (skeleton.joint_index(name) < 0) {
      throw Error(Errc::invalid_argument, std::string("the skeleton has no joint '") + name + "'",
                  {}, "use a CMU-style BVH (Debian's assimp-testmodels has them)");
    }
  }
  std::mt19937_64 rng(seed);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) / static_cast<double>(1ULL << 53);
  };

  SimulatedMotion out;
  out.bvh.joints = skeleton.joints;
  out.bvh.channel_count = skeleton.channel_count;
  out.bvh.frame_time_s = 1.0 / kMotionRate;
  out.bvh.frame_count =
      static_cast<std::size_t>(std::ceil((duration_s - first_frame_s) * kMotionRate));
  out.bvh.source = "swh simulate";

  double right_busy_until = 0, left_busy_until = 0;
  for (std::size_t p = 0; p < phrases.size(); ++p) {
    const PhraseCue& cue = phrases[p];
    GestureTruth g;
    g.phrase = static_cast<int>(p);
    bool expressive =
        !cue.functions.empty() && unit_hash(cue.content_key, static_cast<int>(seed % 1000)) < 0.5;
    g.gesture_class = expressive ? GestureClass::expressive : GestureClass::descriptive;
    if (expressive) {
      for (const std::string& f : cue.functions) g.key += (g.key.empty() ? "" : ",") + f;
    } else {
      g.key = cue.content_key;
    }
    g.jitter_s = uniform(-0.04, 0.04);
    g.stroke_peak_s = cue.accent_s + g.jitter_s;
    // The stroke is the fastest phase by construction: it covers most of the way in 0.25 s,
    // while the retraction takes 0.8 s for all of it.
    const double stroke = 0.25;
    g.stroke_start_s = g.stroke_peak_s - stroke / 2;
    g.stroke_end_s = g.stroke_peak_s + stroke / 2;
    g.preparation_start_s = std::max(0.0, g.stroke_start_s - 0.5);
    g.hold_end_s = g.stroke_end_s + uniform(0.15, 0.3);
    g.retraction_end_s = g.hold_end_s + 0.8;
    // Each arm makes one gesture at a time: the preferred arm (from the key) if it is free, else
    // the other; a phrase whose accent comes while both are busy gets no gesture.
    std::string preferred = unit_hash(g.key, 1) < 0.7 ? "right" : "left";
    std::string other = preferred == "right" ? "left" : "right";
    auto free_at = [&](const std::string& arm) {
      return (arm == "right" ? right_busy_until : left_busy_until) <= g.preparation_start_s;
    };
    if (free_at(preferred)) {
      g.arm = preferred;
    } else if (free_at(other)) {
      g.arm = other;
    } else {
      continue;
    }
    (g.arm == "right" ? right_busy_until : left_busy_until) = g.retraction_end_s;
    out.gestures.push_back(g);
  }

  std::span<const double> rest = skeleton.frame(0);
  const double sway_phase = uniform(0, 2 * std::numbers::pi);
  const formats::BvhJoint& hips =
      out.bvh.joints[static_cast<std::size_t>(skeleton.joint_index("Hips"))];
  int hips_yaw = rotation_channel(hips, formats::BvhChannel::y_rotation);
  out.bvh.values.resize(out.bvh.frame_count * out.bvh.channel_count);
  for (std::size_t f = 0; f < out.bvh.frame_count; ++f) {
    double t = first_frame_s + static_cast<double>(f) / kMotionRate;
    double* values = out.bvh.values.data() + f * out.bvh.channel_count;
    std::copy(rest.begin(), rest.end(), values);
    // Idle sway: a slow turn of the hips, as a standing speaker shifts weight.
    if (hips_yaw >= 0)
      values[hips_yaw] += 2.0 * std::sin(2 * std::numbers::pi * 0.15 * t + sway_phase);
    // CMU captures begin in a T-pose: the arms are lowered to the speaker's sides.
    for (bool right : {true, false}) {
      const formats::BvhJoint& arm = out.bvh.joints[static_cast<std::size_t>(
          skeleton.joint_index(right ? "RightArm" : "LeftArm"))];
      int lower = rotation_channel(arm, formats::BvhChannel::z_rotation);
      if (lower >= 0) values[lower] += (right ? 1 : -1) * kArmsDown_deg;
    }
    for (const GestureTruth& g : out.gestures) {
      double a = gesture_profile(g, t);
      if (a == 0) continue;
      // The gesture's shape: how far the upper arm lifts and the elbow bends, from its key.
      double lift = 35 + 30 * unit_hash(g.key, 2), bend = 30 + 40 * unit_hash(g.key, 3);
      bool right = g.arm == "right";
      const formats::BvhJoint& arm = out.bvh.joints[static_cast<std::size_t>(
          skeleton.joint_index(right ? "RightArm" : "LeftArm"))];
      const formats::BvhJoint& fore = out.bvh.joints[static_cast<std::size_t>(
          skeleton.joint_index(right ? "RightForeArm" : "LeftForeArm"))];
      int arm_lift = rotation_channel(arm, formats::BvhChannel::z_rotation);
      int arm_forward = rotation_channel(arm, formats::BvhChannel::y_rotation);
      int elbow = rotation_channel(fore, formats::BvhChannel::x_rotation);
      if (arm_lift >= 0) values[arm_lift] -= (right ? 1 : -1) * a * lift;
      if (arm_forward >= 0) values[arm_forward] += (right ? -1 : 1) * a * 0.5 * lift;
      if (elbow >= 0) values[elbow] += a * bend;
    }
  }
  return out;
}

}  // namespace swh::simulate
