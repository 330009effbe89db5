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
  geometry::fillDenseBounds(bounds_, A, lb, ub);
}

}  // namespace hqp::controller
