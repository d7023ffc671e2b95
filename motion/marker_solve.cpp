#include "motion/marker_solve.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace swh::motion {
namespace {

// A marker counts as moved when its residual is this many times what the calibration left it,
// and above a floor that noise does not reach.
constexpr double kMovedFactor = 3;
constexpr double kMovedFloor_mm = 3;
constexpr int kMovedMinFrames = 10;
constexpr int kMovedMaxMarkers = 5;
constexpr std::size_t kStarts = 24;

struct FramesSolved {
  std::vector<BodyPose> poses;
  std::vector<FrameFit> fits;
  std::vector<double> marker_rms_mm;
  std::vector<int> marker_frames;  // frames each marker was seen in
  double rms_mm = 0;
};

// The first seen frame's pose, from the best of several starts: the rest pose on the markers,
// and some of the performer's poses `starts` moved onto them (a take that begins crouched or
// turned away finds its pose where the rest pose would not).
BodyPose first_pose(InverseKinematics& ik, const Eigen::Vector3d* observed, const char* seen,
                    const std::vector<BodyPose>& starts) {
  std::vector<BodyPose> candidates = {ik.initial_pose(observed, seen)};
  const std::size_t tries = std::min<std::size_t>(starts.size(), kStarts);
  for (std::size_t k = 0; k < tries; ++k) {
    candidates.push_back(starts[k * starts.size() / tries]);
    ik.move_onto(observed, seen, candidates.back());
  }
  BodyPose best;
  double best_rms = 1e300;
  for (BodyPose& candidate : candidates) {
    const FrameFit fit = ik.solve(observed, seen, candidate, nullptr);
    if (fit.rms_mm < best_rms) {
      best_rms = fit.rms_mm;
      best = candidate;
    }
  }
  return best;
}

FramesSolved solve_frames(const Subject& subject, const MarkerFrames& frames,
                          const IkOptions& options, const std::vector<BodyPose>& starts) {
  FramesSolved out;
  IkOptions first = options;
  first.max_iterations = std::max(200, options.max_iterations);
  InverseKinematics start(subject, first), ik(subject, options);
  BodyPose pose = BodyPose::rest(subject.body);
  bool started = false;
  std::vector<double> squares(frames.markers, 0);
  out.marker_frames.assign(frames.markers, 0);
  double all_squares = 0;
  int all_seen = 0;
  WorldPose world;
  out.poses.reserve(frames.frames);
  for (std::size_t f = 0; f < frames.frames; ++f) {
    const Eigen::Vector3d* observed = frames.frame(f);
    const char* seen = frames.seen_in(f);
    FrameFit fit;
    if (!started) {
      pose = first_pose(start, observed, seen, starts);
      fit = start.solve(observed, seen, pose, nullptr);
      started = fit.seen > 0;
    } else {
      fit = ik.solve(observed, seen, pose, &out.poses.back());
    }
    out.fits.push_back(fit);
    out.poses.push_back(pose);
    all_squares += fit.rms_mm * fit.rms_mm * fit.seen;
    all_seen += fit.seen;
    world_pose(subject.body, pose, world);
    for (std::size_t m = 0; m < frames.markers; ++m) {
      if (!seen[m] || subject.weights[m] <= 0) continue;
      squares[m] += (marker_position(subject, world, m) - observed[m]).squaredNorm();
      ++out.marker_frames[m];
    }
  }
  for (std::size_t m = 0; m < frames.markers; ++m)
    out.marker_rms_mm.push_back(out.marker_frames[m] ? std::sqrt(squares[m] / out.marker_frames[m])
                                                     : 0);
  out.rms_mm = all_seen ? std::sqrt(all_squares / all_seen) : 0;
  return out;
}

// Each marker's place on its segment from poses the others decided: the mean, over the frames
// it was seen in, of where it sat in its segment's frame.
Eigen::Vector3d place_on_segment(const Subject& subject, std::size_t marker,
                                 const MarkerFrames& frames, const std::vector<BodyPose>& poses) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  WorldPose world;
  const std::size_t s = static_cast<std::size_t>(subject.segments[marker]);
  for (std::size_t f = 0; f < frames.frames; ++f) {
    if (!frames.seen_in(f)[marker]) continue;
    world_pose(subject.body, poses[f], world);
    sum += world.rotations[s].transpose() * (frames.frame(f)[marker] - world.positions[s]);
    ++n;
  }
  return n ? Eigen::Vector3d(sum / n) : subject.offsets_mm[marker];
}

void write_motion(const Subject& subject, const formats::BvhMotion& skeleton,
                  const MarkerFrames& frames, const std::vector<BodyPose>& poses,
                  formats::BvhMotion& bvh) {
  bvh.source = skeleton.source + " solved";
  bvh.joints = skeleton.joints;
  for (std::size_t j = 0; j < bvh.joints.size(); ++j)
    if (bvh.joints[j].parent >= 0)
      bvh.joints[j].offset = subject.body.offset_mm(j) / subject.mm_per_unit;
  bvh.channel_count = skeleton.channel_count;
  bvh.frame_time_s = frames.rate_hz > 0 ? 1.0 / frames.rate_hz : skeleton.frame_time_s;
  bvh.frame_count = poses.size();
  bvh.values.assign(bvh.frame_count * bvh.channel_count, 0.0);
  std::vector<Eigen::Vector3d> angles(bvh.joints.size(), Eigen::Vector3d::Zero());
  for (std::size_t f = 0; f < poses.size(); ++f) {
    const BodyPose& pose = poses[f];
    double* values = bvh.values.data() + f * bvh.channel_count;
    for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
      const formats::BvhJoint& joint = bvh.joints[j];
      bool rotates = false;
      for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        const formats::BvhChannel channel = joint.channels[c];
        if (channel >= formats::BvhChannel::x_rotation) {
          rotates = true;
        } else if (joint.parent < 0) {
          const int axis = static_cast<int>(channel);
          values[joint.first_channel + c] =
              pose.root_mm[axis] / subject.mm_per_unit - joint.offset[axis];
        }
      }
      if (!rotates) continue;
      angles[j] = rotation_channels_near(pose.rotations[j], joint.channels, angles[j]);
      int k = 0;
      for (std::size_t c = 0; c < joint.channels.size(); ++c)
        if (joint.channels[c] >= formats::BvhChannel::x_rotation)
          values[joint.first_channel + c] = angles[j][k++];
    }
  }
}

}  // namespace

SolvedTake solve_take(const Subject& subject, const formats::BvhMotion& skeleton,
                      const MarkerFrames& frames, const IkOptions& options,
                      const std::vector<BodyPose>& starts) {
  SolvedTake out;
  out.mm_per_unit = subject.mm_per_unit;
  out.subject = subject;
  FramesSolved solved = solve_frames(subject, frames, options, starts);

  // Markers moved since the calibration, the worst first (a moved marker raises its
  // neighbours' residuals too): each placed again from the poses the other markers decide.
  for (int round = 0; round < kMovedMaxMarkers; ++round) {
    std::optional<std::size_t> worst;
    for (std::size_t m = 0; m < frames.markers && m < subject.calibrated_rms_mm.size(); ++m) {
      const bool moved = solved.marker_frames[m] >= kMovedMinFrames &&
                         solved.marker_rms_mm[m] >
                             std::max(kMovedFactor * subject.calibrated_rms_mm[m], kMovedFloor_mm);
      if (moved && (!worst || solved.marker_rms_mm[m] > solved.marker_rms_mm[*worst])) worst = m;
    }
    if (!worst) break;
    const std::size_t m = *worst;
    Subject without = out.subject;
    without.weights[m] = 0;
    const FramesSolved by_the_others = solve_frames(without, frames, options, starts);
    const Eigen::Vector3d place = place_on_segment(out.subject, m, frames, by_the_others.poses);
    out.moved.push_back(
        {subject.labels[m], solved.marker_rms_mm[m], (place - out.subject.offsets_mm[m]).norm()});
    out.subject.offsets_mm[m] = place;
    solved = solve_frames(out.subject, frames, options, starts);
  }
  write_motion(out.subject, skeleton, frames, solved.poses, out.bvh);
  out.frames = std::move(solved.fits);
  out.marker_rms_mm = std::move(solved.marker_rms_mm);
  out.rms_mm = solved.rms_mm;
  return out;
}

}  // namespace swh::motion
