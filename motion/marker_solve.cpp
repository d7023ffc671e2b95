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
// A frame the warm start fits this badly may have left the body's basin (a leg bent the wrong
// way after its markers' gap): it is solved afresh from the starts, at most this often, and
// kept if that fits it far better.
constexpr double kLost_mm = 15;
constexpr double kRetry_s = 0.25;
constexpr double kRecoveredShare = 0.5;

struct FramesSolved {
  std::vector<BodyPose> poses;
  std::vector<FrameFit> fits;
  std::vector<double> marker_rms_mm;
  std::vector<int> marker_frames;  // frames each marker was seen in
  double rms_mm = 0;
};

// The first seen frame's pose, from the best of several starts: the rest pose on the markers,
// and some of the performer's poses `starts` moved onto them (a take that begins crouched or
// turned away finds its pose where the rest pose would not). `fit`: the best one's.
BodyPose first_pose(InverseKinematics& ik, const Eigen::Vector3d* observed, const char* seen,
                    const std::vector<BodyPose>& starts, FrameFit& fit) {
  std::vector<BodyPose> candidates = {ik.initial_pose(observed, seen)};
  const std::size_t tries = std::min<std::size_t>(starts.size(), kStarts);
  for (std::size_t k = 0; k < tries; ++k) {
    candidates.push_back(starts[k * starts.size() / tries]);
    ik.move_onto(observed, seen, candidates.back());
  }
  BodyPose best;
  fit.rms_mm = 1e300;
  for (BodyPose& candidate : candidates) {
    const FrameFit tried = ik.solve(observed, seen, candidate, nullptr);
    if (tried.rms_mm < fit.rms_mm) {
      fit = tried;
      best = candidate;
    }
  }
  return best;
}

// Frames before `recovered`, solved again backward from it (each warm started from, and smooth
// toward, the frame after it) for as long as that fits them better than the forward solve did.
void solve_backward_from(std::size_t recovered, const Subject& subject, const MarkerFrames& frames,
                         const IkOptions& options, FramesSolved& out) {
  InverseKinematics backward(subject, options, frames.rate_hz);
  for (std::size_t f = recovered; f-- > 0;) {
    BodyPose pose = out.poses[f + 1];
    const FrameFit fit =
        backward.solve(frames.frame(f), frames.seen_in(f), pose, &out.poses[f + 1]);
    if (fit.rms_mm >= out.fits[f].rms_mm) break;
    out.poses[f] = std::move(pose);
    out.fits[f] = fit;
  }
}

// A joint none of whose markers (its segment's and those below it) is seen has nothing to
// solve it in that frame: through such a gap the smoothness term only holds it, and it snaps
// when they return. Its rotation is instead carried from the frame before the gap to the frame
// after it, evenly (slerp), as a studio's gap fill does. The markers' residuals do not change.
void fill_gaps(const Subject& subject, const MarkerFrames& frames, std::vector<BodyPose>& poses) {
  const std::size_t joints = subject.body.size();
  std::vector<char> decided(frames.frames * joints, 0);
  for (std::size_t f = 0; f < frames.frames; ++f)
    for (std::size_t m = 0; m < frames.markers; ++m)
      if (frames.seen_in(f)[m] && subject.weights[m] > 0)
        for (int j = subject.segments[m]; j >= 0;
             j = subject.body.parents[static_cast<std::size_t>(j)])
          decided[f * joints + static_cast<std::size_t>(j)] = 1;
  for (std::size_t j = 1; j < joints; ++j) {
    std::size_t f = 0;
    while (f < frames.frames) {
      if (decided[f * joints + j]) {
        ++f;
        continue;
      }
      std::size_t end = f;
      while (end < frames.frames && !decided[end * joints + j]) ++end;
      if (f > 0 && end < frames.frames) {
        const Eigen::Quaterniond before = poses[f - 1].rotations[j],
                                 after = poses[end].rotations[j];
        const auto span = static_cast<double>(end - f + 1);
        for (std::size_t g = f; g < end; ++g)
          poses[g].rotations[j] = before.slerp(static_cast<double>(g - f + 1) / span, after);
      }
      f = end;
    }
  }
}

FramesSolved solve_frames(const Subject& subject, const MarkerFrames& frames,
                          const IkOptions& options, const std::vector<BodyPose>& starts) {
  FramesSolved out;
  IkOptions first = options;
  first.max_iterations = std::max(200, options.max_iterations);
  InverseKinematics start(subject, first), ik(subject, options, frames.rate_hz);
  BodyPose pose = BodyPose::rest(subject.body);
  bool started = false;
  const auto retry_frames = static_cast<std::size_t>(std::max(1.0, kRetry_s * frames.rate_hz));
  std::size_t next_retry = 0;
  out.poses.reserve(frames.frames);
  for (std::size_t f = 0; f < frames.frames; ++f) {
    const Eigen::Vector3d* observed = frames.frame(f);
    const char* seen = frames.seen_in(f);
    FrameFit fit;
    if (!started) {
      pose = first_pose(start, observed, seen, starts, fit);
      started = fit.seen > 0;
    } else {
      fit = ik.solve(observed, seen, pose, &out.poses.back());
      if (fit.rms_mm > kLost_mm && f >= next_retry) {
        next_retry = f + retry_frames;
        FrameFit fresh_fit;
        BodyPose fresh = first_pose(start, observed, seen, starts, fresh_fit);
        if (fresh_fit.rms_mm < kRecoveredShare * fit.rms_mm) {
          pose = std::move(fresh);
          fit = fresh_fit;
          out.fits.push_back(fit);
          out.poses.push_back(pose);
          solve_backward_from(f, subject, frames, options, out);
          continue;
        }
      }
    }
    out.fits.push_back(fit);
    out.poses.push_back(pose);
  }
  fill_gaps(subject, frames, out.poses);

  std::vector<double> squares(frames.markers, 0);
  out.marker_frames.assign(frames.markers, 0);
  double all_squares = 0;
  int all_seen = 0;
  WorldPose world;
  for (std::size_t f = 0; f < frames.frames; ++f) {
    const FrameFit& fit = out.fits[f];
    all_squares += fit.rms_mm * fit.rms_mm * fit.seen;
    all_seen += fit.seen;
    world_pose(subject.body, out.poses[f], world);
    for (std::size_t m = 0; m < frames.markers; ++m) {
      if (!frames.seen_in(f)[m] || subject.weights[m] <= 0) continue;
      squares[m] += (marker_position(subject, world, m) - frames.frame(f)[m]).squaredNorm();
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
  std::vector<bool> tried(frames.markers, false);
  for (int round = 0; round < kMovedMaxMarkers; ++round) {
    std::optional<std::size_t> worst;
    for (std::size_t m = 0; m < frames.markers && m < subject.calibrated_rms_mm.size(); ++m) {
      const bool moved = !tried[m] && solved.marker_frames[m] >= kMovedMinFrames &&
                         solved.marker_rms_mm[m] >
                             std::max(kMovedFactor * subject.calibrated_rms_mm[m], kMovedFloor_mm);
      if (moved && (!worst || solved.marker_rms_mm[m] > solved.marker_rms_mm[*worst])) worst = m;
    }
    if (!worst) break;
    const std::size_t m = *worst;
    tried[m] = true;
    Subject without = out.subject;
    without.weights[m] = 0;
    const FramesSolved by_the_others = solve_frames(without, frames, options, starts);
    Subject placed = out.subject;
    placed.offsets_mm[m] = place_on_segment(out.subject, m, frames, by_the_others.poses);
    FramesSolved with_it_placed = solve_frames(placed, frames, options, starts);
    // A marker whose residual the other markers' misfit raised fits no better placed again.
    if (with_it_placed.rms_mm >= solved.rms_mm) continue;
    out.moved.push_back({subject.labels[m], solved.marker_rms_mm[m],
                         (placed.offsets_mm[m] - out.subject.offsets_mm[m]).norm()});
    out.subject = std::move(placed);
    solved = std::move(with_it_placed);
  }
  write_motion(out.subject, skeleton, frames, solved.poses, out.bvh);
  out.frames = std::move(solved.fits);
  out.marker_rms_mm = std::move(solved.marker_rms_mm);
  out.rms_mm = solved.rms_mm;
  return out;
}

}  // namespace swh::motion
