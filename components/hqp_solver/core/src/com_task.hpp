// Centre-of-mass task (private header of the core): e = p_WCom - p*, rows of J_WCom.
#pragma once

#include "hqp_controller/task.hpp"

namespace hqp::controller {

class ComTask final : public Task {
 public:
  explicit ComTask(const TaskConfig& config);
  int rows() const override { return static_cast<int>(config_.axes.size()); }
  std::string rowLabel(int i) const override;
  void captureInitial(const TaskContext& ctx) override;
  void compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lb,
               Eigen::Ref<Eigen::VectorXd> ub) override;
  void setTarget(const TargetUpdate& target) override;

 private:
  Eigen::Vector3d target_;
};

}  // namespace hqp::controller
