// Position / orientation / pose of an operational frame, in the world.
//   position:    e = p_WF - p*,            rows of the world-aligned linear Jacobian
//   orientation: e = log(R_WF R*^T) (in W), rows of Jl^-1(e) J_angular
// Selected axes keep a subset of these rows.
#include "frame_task.hpp"

#include <stdexcept>

#include "hqp/geometry/kinematics.hpp"
#include "hqp_controller/rotation.hpp"

namespace hqp::controller {

FrameTask::FrameTask(const TaskConfig& config, int frame_id, int nv)
    : Task(config), frame_id_(frame_id), J_(6, nv), tmp_(3, nv), target_p_(Eigen::Vector3d::Map(config.target_position.data())),
      target_R_(Eigen::Quaterniond(config.target_quaternion[3], config.target_quaternion[0],
                                   config.target_quaternion[1], config.target_quaternion[2])
                    .toRotationMatrix()) {
  error_.resize(rows());
  e6_.setZero();
}

std::string FrameTask::rowLabel(int i) const {
  static const char* names[6] = {"x", "y", "z", "rx", "ry", "rz"};
  return config_.frame + "." + names[config_.axes[static_cast<size_t>(i)]];
}

void FrameTask::captureInitial(const TaskContext& ctx) {
  if (!config_.target_initial) return;
  const Eigen::Isometry3d& X = ctx.data.X_WF[static_cast<size_t>(frame_id_)];
  target_p_ = X.translation();
  target_R_ = X.linear();
}

void FrameTask::compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lb,
                        Eigen::Ref<Eigen::VectorXd> ub) {
  geometry::frameJacobian(ctx.model, ctx.data, frame_id_, geometry::ReferenceFrame::kWorldAligned, J_);
  const Eigen::Isometry3d& X = ctx.data.X_WF[static_cast<size_t>(frame_id_)];
  e6_.head<3>() = X.translation() - target_p_;
  const bool angular = config_.type != TaskType::kPosition;
  if (angular) {
    const Eigen::Vector3d e = log3(X.linear() * target_R_.transpose());
    e6_.tail<3>() = e;
    // Angular rows become exact derivatives of e: J_e = Jl^-1(e) J_omega (in place, 3 x nv).
    Jl_inv_ = leftJacobianInverse(e);
    tmp_.noalias() = Jl_inv_ * J_.bottomRows<3>();
    J_.bottomRows<3>() = tmp_;
  }
  const double w = config_.weight;
  for (int r = 0; r < rows(); ++r) {
    const int axis = config_.axes[static_cast<size_t>(r)];
    A.row(r) = w * J_.row(axis);
    error_[r] = e6_[axis];
    lb[r] = ub[r] = -w * config_.gain * e6_[axis];
  }
}

void FrameTask::setTarget(const TargetUpdate& t) {
  const TaskType type = config_.type;
  const bool pos = t.kind == TargetUpdate::kPosition || t.kind == TargetUpdate::kPose;
  const bool ori = t.kind == TargetUpdate::kOrientation || t.kind == TargetUpdate::kPose;
  if ((pos && type == TaskType::kOrientation) || (ori && type == TaskType::kPosition) ||
      t.kind == TargetUpdate::kValues) {
    throw std::invalid_argument("task '" + name() + "' (" + toString(type) + ") cannot take a target of kind " +
                                std::to_string(t.kind));
  }
  if (pos) target_p_ = t.position;
  if (ori) {
    if (!(t.orientation.norm() > 1e-9)) throw std::invalid_argument("task '" + name() + "': zero quaternion");
    target_R_ = t.orientation.normalized().toRotationMatrix();
  }
}

}  // namespace hqp::controller
