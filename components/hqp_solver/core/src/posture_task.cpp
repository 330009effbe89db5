#include <stdexcept>

#include "joint_tasks.hpp"

namespace hqp::controller {

PostureTask::PostureTask(const TaskConfig& config, const geometry::Model& model, std::vector<JointRef> joints,
                         Eigen::VectorXd reference, std::vector<std::pair<int, double>> overrides)
    : Task(config), model_(model), joints_(std::move(joints)), reference_(std::move(reference)),
      overrides_(std::move(overrides)) {
  for (const auto& [idx_q, value] : overrides_) reference_[idx_q] = value;
  error_.resize(rows());
}

std::string PostureTask::rowLabel(int i) const {
  return model_.joints[static_cast<size_t>(joints_[static_cast<size_t>(i)].joint)].name;
}

void PostureTask::captureInitial(const TaskContext& ctx) {
  if (!config_.reference_state.empty()) return;  // an SRDF state is fixed; else start from q
  reference_ = ctx.q;
  for (const auto& [idx_q, value] : overrides_) reference_[idx_q] = value;
}

void PostureTask::compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lb,
                          Eigen::Ref<Eigen::VectorXd> ub) {
  A.setZero();
  const double w = config_.weight;
  for (int r = 0; r < rows(); ++r) {
    const JointRef& j = joints_[static_cast<size_t>(r)];
    A(r, j.idx_v) = w;
    error_[r] = ctx.q[j.idx_q] - reference_[j.idx_q];
    lb[r] = ub[r] = -w * config_.gain * error_[r];
  }
}

void PostureTask::setTarget(const TargetUpdate& t) {
  if (t.kind != TargetUpdate::kValues || t.values.size() != joints_.size()) {
    throw std::invalid_argument("task '" + name() + "' (posture) takes " + std::to_string(joints_.size()) +
                                " values (kind 3), in the order of its joints");
  }
  for (size_t r = 0; r < joints_.size(); ++r) reference_[joints_[r].idx_q] = t.values[r];
}

}  // namespace hqp::controller
