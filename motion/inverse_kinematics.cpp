#include "motion/inverse_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

namespace swh::motion {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Vector3d log_of(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd aa(q);
  return aa.angle() * aa.axis();
}

Eigen::Quaterniond exp_of(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1, v.x() / 2, v.y() / 2, v.z() / 2).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

}  // namespace

InverseKinematics::InverseKinematics(const Subject& subject, IkOptions options, double rate_hz)
    : subject_(subject), options_(options), rate_hz_(rate_hz) {
  const BodyModel& body = subject_.body;
  std::vector<bool> solved(body.size(), false);
  for (int segment : subject_.segments)
    for (int j = segment; j >= 0; j = body.parents[static_cast<std::size_t>(j)])
      solved[static_cast<std::size_t>(j)] = !body.end_sites[static_cast<std::size_t>(j)];
  parameter_of_joint_.assign(body.size(), -1);
  frames_unseen_.assign(body.size(), 0);
  for (std::size_t j = 0; j < body.size(); ++j) {
    if (!solved[j]) continue;
    parameter_of_joint_[j] = 1 + static_cast<int>(solved_joints_.size());
    solved_joints_.push_back(static_cast<int>(j));
  }
  for (int segment : subject_.segments) {
    std::vector<int> chain;
    for (int j = segment; j >= 0; j = body.parents[static_cast<std::size_t>(j)])
      if (parameter_of_joint_[static_cast<std::size_t>(j)] > 0) chain.push_back(j);
    std::reverse(chain.begin(), chain.end());
    chains_.push_back(std::move(chain));
  }
}

BodyPose InverseKinematics::initial_pose(const Eigen::Vector3d* observed, const char* seen) const {
  BodyPose pose = BodyPose::rest(subject_.body);
  WorldPose world;
  world_pose(subject_.body, pose, world);
  // Kabsch: the rotation and translation that best carry the rest pose's markers onto the
  // seen ones.
  std::vector<Eigen::Vector3d> model, data;
  for (std::size_t m = 0; m < subject_.segments.size(); ++m) {
    if (!seen[m]) continue;
    model.push_back(marker_position(subject_, world, m));
    data.push_back(observed[m]);
  }
  if (data.empty()) return pose;
  Eigen::Vector3d model_mean = Eigen::Vector3d::Zero(), data_mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < data.size(); ++i) {
    model_mean += model[i];
    data_mean += data[i];
  }
  model_mean /= static_cast<double>(data.size());
  data_mean /= static_cast<double>(data.size());
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  if (data.size() >= 3) {
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < data.size(); ++i)
      covariance += (data[i] - data_mean) * (model[i] - model_mean).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
    rotation = svd.matrixU() * d * svd.matrixV().transpose();
  }
  pose.rotations[0] = Eigen::Quaterniond(rotation);
  pose.root_mm = data_mean - rotation * model_mean;
  return pose;
}

void InverseKinematics::move_onto(const Eigen::Vector3d* observed, const char* seen,
                                  BodyPose& pose) const {
  WorldPose world;
  world_pose(subject_.body, pose, world);
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  int n = 0;
  for (std::size_t m = 0; m < subject_.segments.size(); ++m) {
    if (!seen[m]) continue;
    shift += observed[m] - marker_position(subject_, world, m);
    ++n;
  }
  if (n) pose.root_mm += shift / n;
}

double InverseKinematics::pull(std::size_t joint) const {
  return joint < subject_.stiffness.size() && subject_.stiffness[joint] > 0
             ? subject_.stiffness[joint]
             : options_.rest_pull;
}

double InverseKinematics::cost(const Eigen::Vector3d* observed, const char* seen,
                               const BodyPose& pose, const BodyPose* previous) {
  world_pose(subject_.body, pose, world_);
  double total = 0;
  for (std::size_t m = 0; m < subject_.segments.size(); ++m) {
    if (!seen[m]) continue;
    total +=
        subject_.weights[m] * (marker_position(subject_, world_, m) - observed[m]).squaredNorm();
  }
  for (int j : solved_joints_) {
    const Eigen::Quaterniond& r = pose.rotations[static_cast<std::size_t>(j)];
    if (j != 0) total += pull(static_cast<std::size_t>(j)) * log_of(r).squaredNorm();
    if (previous)
      total +=
          options_.smoothness *
          log_of(previous->rotations[static_cast<std::size_t>(j)].conjugate() * r).squaredNorm();
  }
  return total;
}

FrameFit InverseKinematics::solve(const Eigen::Vector3d* observed, const char* seen, BodyPose& pose,
                                  const BodyPose* previous) {
  FrameFit fit;
  const std::size_t markers = subject_.segments.size();
  for (std::size_t m = 0; m < markers; ++m) fit.seen += seen[m] ? 1 : 0;
  const Eigen::Index n = 3 * (1 + static_cast<Eigen::Index>(solved_joints_.size()));
  Eigen::MatrixXd H(n, n);
  Eigen::VectorXd g(n), step(n);
  double current = cost(observed, seen, pose, previous);
  double lambda = 1e-3;
  const double limit = options_.joint_limit_deg * std::numbers::pi / 180;
  const double max_turn = rate_hz_ > 0 && previous
                              ? options_.max_joint_speed_deg_s * std::numbers::pi / 180 / rate_hz_
                              : 0;
  std::vector<Eigen::Matrix3d> blocks;
  for (int iteration = 0; fit.seen > 0 && iteration < options_.max_iterations; ++iteration) {
    fit.iterations = iteration + 1;
    world_pose(subject_.body, pose, world_);
    H.setZero();
    g.setZero();
    for (std::size_t m = 0; m < markers; ++m) {
      if (!seen[m]) continue;
      const Eigen::Vector3d p = marker_position(subject_, world_, m);
      const Eigen::Vector3d r = p - observed[m];
      const double w = subject_.weights[m];
      const std::vector<int>& chain = chains_[m];
      // Block 0 is the root's translation (the identity); then the chain's joints.
      blocks.resize(1 + chain.size());
      blocks[0].setIdentity();
      for (std::size_t c = 0; c < chain.size(); ++c) {
        const std::size_t j = static_cast<std::size_t>(chain[c]);
        blocks[1 + c] = -skew(p - world_.positions[j]) * world_.rotations[j];
      }
      for (std::size_t a = 0; a < blocks.size(); ++a) {
        const Eigen::Index ia =
            a == 0 ? 0 : 3 * parameter_of_joint_[static_cast<std::size_t>(chain[a - 1])];
        g.segment<3>(ia) += w * blocks[a].transpose() * r;
        for (std::size_t b = a; b < blocks.size(); ++b) {
          const Eigen::Index ib =
              b == 0 ? 0 : 3 * parameter_of_joint_[static_cast<std::size_t>(chain[b - 1])];
          const Eigen::Matrix3d block = w * blocks[a].transpose() * blocks[b];
          H.block<3, 3>(ia, ib) += block;
          if (ib != ia) H.block<3, 3>(ib, ia) += block.transpose();
        }
      }
    }
    for (int j : solved_joints_) {
      const std::size_t jj = static_cast<std::size_t>(j);
      const Eigen::Index i = 3 * parameter_of_joint_[jj];
      const Eigen::Quaterniond& rotation = pose.rotations[jj];
      if (j != 0) {
        H.block<3, 3>(i, i).diagonal().array() += pull(jj);
        g.segment<3>(i) += pull(jj) * log_of(rotation);
      }
      if (previous) {
        H.block<3, 3>(i, i).diagonal().array() += options_.smoothness;
        g.segment<3>(i) +=
            options_.smoothness * log_of(previous->rotations[jj].conjugate() * rotation);
      }
    }
    bool accepted = false;
    while (!accepted && lambda < 1e10) {
      Eigen::MatrixXd damped = H;
      damped.diagonal() += lambda * (H.diagonal().array() + 1e-9).matrix();
      step = damped.ldlt().solve(-g);
      BodyPose candidate = pose;
      candidate.root_mm += step.segment<3>(0);
      for (int j : solved_joints_) {
        const std::size_t jj = static_cast<std::size_t>(j);
        Eigen::Quaterniond& rotation = candidate.rotations[jj];
        rotation = (rotation * exp_of(step.segment<3>(3 * parameter_of_joint_[jj]))).normalized();
        if (max_turn > 0) {
          const double most = max_turn * (1 + frames_unseen_[jj]);
          const Eigen::Vector3d turn = log_of(previous->rotations[jj].conjugate() * rotation);
          if (turn.norm() > most)
            rotation = previous->rotations[jj] * exp_of(turn * (most / turn.norm()));
        }
        if (j == 0) continue;
        const Eigen::AngleAxisd aa(rotation);
        if (aa.angle() > limit) rotation = Eigen::Quaterniond(Eigen::AngleAxisd(limit, aa.axis()));
      }
      const double trial = cost(observed, seen, candidate, previous);
      if (trial <= current) {
        accepted = true;
        const double gain = current - trial;
        pose = std::move(candidate);
        current = trial;
        lambda = std::max(lambda / 3, 1e-9);
        if (step.lpNorm<Eigen::Infinity>() < 1e-6 || gain <= 1e-4 * current) {
          iteration = options_.max_iterations;
        }
      } else {
        lambda *= 4;
      }
    }
    if (!accepted) break;
  }
  for (int& unseen : frames_unseen_) unseen = previous ? unseen + 1 : 0;
  for (std::size_t m = 0; m < markers; ++m)
    if (seen[m])
      for (int j : chains_[m]) frames_unseen_[static_cast<std::size_t>(j)] = 0;
  double squares = 0;
  world_pose(subject_.body, pose, world_);
  for (std::size_t m = 0; m < markers; ++m)
    if (seen[m]) squares += (marker_position(subject_, world_, m) - observed[m]).squaredNorm();
  fit.rms_mm = fit.seen ? std::sqrt(squares / fit.seen) : 0;
  fit.confidence = static_cast<double>(fit.seen) /
                   static_cast<double>(std::max<std::size_t>(1, markers)) /
                   (1 + (fit.rms_mm / 5) * (fit.rms_mm / 5));
  return fit;
}

}  // namespace swh::motion
