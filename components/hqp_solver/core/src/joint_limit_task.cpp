#include "joint_tasks.hpp"

namespace hqp::controller {

JointLimitTask::JointLimitTask(const TaskConfig& config, const geometry::Model& model) : Task(config) {
  params_.dt = config.dt;
  params_.k = config.k;
  params_.velocity_limits = config.velocity_limits;
  for (const geometry::Joint& j : model.joints) {
    if (j.type == geometry::JointType::kFreeFlyer) continue;
    labels_.push_back(j.name);
  }
  rows_ = static_cast<int>(labels_.size());
  bounds_.reserve(labels_.size());
}

void JointLimitTask::compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lb,
                             Eigen::Ref<Eigen::VectorXd> ub) {
  geometry::jointLimitBounds(ctx.model, ctx.q, params_, bounds_);
  if (!ctx.rows_kept) {
    geometry::fillDenseBounds(bounds_, A, lb, ub);
    return;
  }
  // Same rows as last time: A is the constant selection, only the bounds move with q.
  for (size_t r = 0; r < bounds_.size(); ++r) {
    lb[static_cast<Eigen::Index>(r)] = bounds_[r].lb;
    ub[static_cast<Eigen::Index>(r)] = bounds_[r].ub;
  }
}

}  // namespace hqp::controller
