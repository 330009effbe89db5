#include "com_task.hpp"

#include <stdexcept>

namespace hqp::controller {

ComTask::ComTask(const TaskConfig& config)
    : Task(config), target_(Eigen::Vector3d::Map(config.target_position.data())) {
  error_.resize(rows());
}

std::string ComTask::rowLabel(int i) const {
  return std::string("com.") + static_cast<char>('x' + config_.axes[static_cast<size_t>(i)]);
}

void ComTask::captureInitial(const TaskContext& ctx) {
  if (config_.target_initial) target_ = ctx.data.p_WCom;
}

void ComTask::compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lb,
                      Eigen::Ref<Eigen::VectorXd> ub) {
  // The controller runs centerOfMassJacobian() before the tasks when the stack has a CoM task.
  const double w = config_.weight;
  for (int r = 0; r < rows(); ++r) {
    const int axis = config_.axes[static_cast<size_t>(r)];
    A.row(r) = w * ctx.data.J_WCom.row(axis);
    error_[r] = ctx.data.p_WCom[axis] - target_[axis];
    lb[r] = ub[r] = -w * config_.gain * error_[r];
  }
}

void ComTask::setTarget(const TargetUpdate& t) {
  if (t.kind == TargetUpdate::kPosition || t.kind == TargetUpdate::kPose) {
    target_ = t.position;
  } else if (t.kind == TargetUpdate::kValues && t.values.size() == 3) {
    target_ = Eigen::Vector3d(t.values[0], t.values[1], t.values[2]);
  } else {
    throw std::invalid_argument("task '" + name() + "' (com) takes a position or 3 values");
  }
}

}  // namespace hqp::controller
