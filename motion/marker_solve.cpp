#include "motion/marker_solve.hpp"

#include <cmath>

namespace swh::motion {

SolvedTake solve_take(const Subject& subject, const formats::BvhMotion& skeleton,
                      const MarkerFrames& frames, const IkOptions& options) {
  SolvedTake out;
  out.mm_per_unit = subject.mm_per_unit;
  formats::BvhMotion& bvh = out.bvh;
  bvh.source = skeleton.source + " solved";
  bvh.joints = skeleton.joints;
  for (std::size_t j = 0; j < bvh.joints.size(); ++j)
    if (bvh.joints[j].parent >= 0)
      bvh.joints[j].offset *= subject.body.scales[j] / subject.mm_per_unit;
  bvh.channel_count = skeleton.channel_count;
  bvh.frame_time_s = frames.rate_hz > 0 ? 1.0 / frames.rate_hz : skeleton.frame_time_s;
  bvh.frame_count = frames.frames;
  bvh.values.assign(bvh.frame_count * bvh.channel_count, 0.0);

  IkOptions first = options;
  first.max_iterations = std::max(200, options.max_iterations);
  InverseKinematics start(subject, first), ik(subject, options);
  BodyPose pose = BodyPose::rest(subject.body), previous;
  bool started = false;
  std::vector<Eigen::Vector3d> angles(bvh.joints.size(), Eigen::Vector3d::Zero());
  std::vector<double> squares(frames.markers, 0);
  std::vector<int> counts(frames.markers, 0);
  double all_squares = 0;
  int all_seen = 0;
  WorldPose world;
  for (std::size_t f = 0; f < frames.frames; ++f) {
    const Eigen::Vector3d* observed = frames.frame(f);
    const char* seen = frames.seen_in(f);
    FrameFit fit;
    if (!started) {
      pose = start.initial_pose(observed, seen);
      fit = start.solve(observed, seen, pose, nullptr);
      started = fit.seen > 0;
    } else {
      previous = pose;
      fit = ik.solve(observed, seen, pose, &previous);
    }
    out.frames.push_back(fit);
    all_squares += fit.rms_mm * fit.rms_mm * fit.seen;
    all_seen += fit.seen;
    world_pose(subject.body, pose, world);
    for (std::size_t m = 0; m < frames.markers; ++m) {
      if (!seen[m]) continue;
      const std::size_t s = static_cast<std::size_t>(subject.segments[m]);
      squares[m] += (world.positions[s] + world.rotations[s] * subject.offsets_mm[m] - observed[m])
                        .squaredNorm();
      ++counts[m];
    }
    double* values = bvh.values.data() + f * bvh.channel_count;
    for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
      const formats::BvhJoint& joint = bvh.joints[j];
      if (joint.channels.empty()) continue;
      bool rotates = false;
      for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        double& value = values[joint.first_channel + c];
        switch (joint.channels[c]) {
          case formats::BvhChannel::x_position:
          case formats::BvhChannel::y_position:
          case formats::BvhChannel::z_position: {
            if (joint.parent >= 0) break;
            const int axis = static_cast<int>(joint.channels[c]);
            value = pose.root_mm[axis] / subject.mm_per_unit - joint.offset[axis];
            break;
          }
          default:
            rotates = true;
        }
      }
      if (!rotates) continue;
      angles[j] = rotation_channels_near(pose.rotations[j], joint.channels, angles[j]);
      int k = 0;
      for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        const formats::BvhChannel channel = joint.channels[c];
        if (channel == formats::BvhChannel::x_rotation ||
            channel == formats::BvhChannel::y_rotation ||
            channel == formats::BvhChannel::z_rotation)
          values[joint.first_channel + c] = angles[j][k++];
      }
    }
  }
  for (std::size_t m = 0; m < frames.markers; ++m)
    out.marker_rms_mm.push_back(counts[m] ? std::sqrt(squares[m] / counts[m]) : 0);
  out.rms_mm = all_seen ? std::sqrt(all_squares / all_seen) : 0;
  return out;
}

}  // namespace swh::motion
