#include "joint_tasks.hpp"

namespace hqp::controller {

VelocityTask::VelocityTask(const TaskConfig& config, std::vector<int> columns, std::vector<std::string> labels)
    : Task(config), columns_(std::move(columns)), labels_(std::move(labels)) {
  error_.resize(rows());
}

void VelocityTask::compute(const TaskContext&, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lb,
                           Eigen::Ref<Eigen::VectorXd> ub) {
  A.setZero();
  for (int r = 0; r < rows(); ++r) A(r, columns_[static_cast<size_t>(r)]) = config_.weight;
  lb.setZero();
  ub.setZero();
  error_.setZero();  // the error of v = 0 is the velocity itself, known only after the solve
}

}  // namespace hqp::controller
