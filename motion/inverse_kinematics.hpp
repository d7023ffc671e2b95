// Inverse kinematics per frame: the root's translation and every joint's rotation that put a
// performer's calibrated markers (motion/subject_calibration.hpp) where the cameras saw them.
// Levenberg–Marquardt over rotation increments (R ← R·exp(δ), so no Euler angle locks), warm
// started from the previous frame, with a smoothness term toward it that carries a joint
// through its markers' gaps, a weak pull toward the skeleton's zero pose for what no marker
// decides (a finger's twist), and a limit on each joint's rotation from that pose and on its turn
// from the previous frame.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "motion/body_model.hpp"

namespace swh::motion {

// A performer's body and markers, as the subject calibration finds them.
struct Subject {
  std::string marker_set;
  BodyModel body;
  double mm_per_unit = 1;  // the template skeleton's unit, on this performer
  std::vector<std::string> labels;
  std::vector<int> segments;                // per marker: the joint it rides on
  std::vector<Eigen::Vector3d> offsets_mm;  // per marker, in its segment's frame
  std::vector<double> weights;
  // Per joint, mm² per rad² of rotation from the zero pose: the set's stiffened joints (a
  // clavicle, the pelvis's halves), else IkOptions::rest_pull.
  std::vector<double> stiffness;
  // Per marker, the residual RMS the calibration left (none: the subject was not calibrated).
  std::vector<double> calibrated_rms_mm;
};

// Where a marker of the subject is in a world pose of its body.
inline Eigen::Vector3d marker_position(const Subject& subject, const WorldPose& world,
                                       std::size_t marker) {
  const std::size_t s = static_cast<std::size_t>(subject.segments[marker]);
  return world.positions[s] + world.rotations[s] * subject.offsets_mm[marker];
}

struct IkOptions {
  int max_iterations = 30;
  // mm² per rad² of a joint's change from the previous frame, and from the zero pose (of a
  // joint the marker set does not stiffen).
  double smoothness = 100;
  double rest_pull = 1;
  double joint_limit_deg = 170;  // from the zero pose; the root turns freely
  // No joint, the root included, turns faster from the previous frame (or from the last frame
  // its markers were seen in): a real body does not (a forearm's fastest twist is about
  // 1000°/s), and a solve that would is leaving one local minimum for another (markers
  // briefly misplaced turn a forearm half round in a frame).
  double max_joint_speed_deg_s = 1500;
};

struct FrameFit {
  double rms_mm = 0;  // the seen markers' distance to the model's, root mean square
  int seen = 0;
  int iterations = 0;
  // Seen markers' share, lowered as the residual grows: 1 / (1 + (rms / 5 mm)²).
  double confidence = 0;
};

class InverseKinematics {
 public:
  // `rate_hz`: the take's frame rate, which bounds each joint's turn from the previous frame
  // (0: unbounded).
  explicit InverseKinematics(const Subject& subject, IkOptions options = {}, double rate_hz = 0);

  // A start for a frame without a previous one: the rest pose turned and moved onto the seen
  // markers as a rigid body.
  BodyPose initial_pose(const Eigen::Vector3d* observed, const char* seen) const;
  // `pose` moved so that its seen markers' centroid is the observed one.
  void move_onto(const Eigen::Vector3d* observed, const char* seen, BodyPose& pose) const;
  // Solves the frame from `pose` (the previous frame's solution, or initial_pose) into `pose`.
  // `previous`, when given, is the smoothness term's reference.
  FrameFit solve(const Eigen::Vector3d* observed, const char* seen, BodyPose& pose,
                 const BodyPose* previous);

  const Subject& subject() const { return subject_; }

 private:
  // The objective at `pose`, leaving its world transforms in world_.
  double cost(const Eigen::Vector3d* observed, const char* seen, const BodyPose& pose,
              const BodyPose* previous);
  double pull(std::size_t joint) const;  // toward the zero pose

  const Subject& subject_;
  IkOptions options_;
  double rate_hz_;
  std::vector<int> parameter_of_joint_;  // block index (1 + k) of a solved joint, or -1
  std::vector<int> solved_joints_;
  std::vector<std::vector<int>> chains_;  // per marker: the solved joints above it, itself too
  // Per joint, the frames since one of the markers it moves was seen: through a gap it may
  // have turned as far as it could in that time.
  std::vector<int> frames_unseen_;
  WorldPose world_;
};

}  // namespace swh::motion
