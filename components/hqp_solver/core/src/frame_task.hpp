// Frame position / orientation / pose task (private header of the core).
#pragma once

#include "hqp/geometry/kinematics.hpp"
#include "hqp_controller/task.hpp"

namespace hqp::controller {

class FrameTask final : public Task {
 public:
  FrameTask(const TaskConfig& config, int frame_id, int nv);
  int rows() const override { return static_cast<int>(config_.axes.size()); }
  std::string rowLabel(int i) const override;
  void captureInitial(const TaskContext& ctx) override;
  void compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lb,
               Eigen::Ref<Eigen::VectorXd> ub) override;
  void setTarget(const TargetUpdate& target) override;

 private:
  int frame_id_;
  geometry::Matrix6X J_;  // sized once: compute() does not allocate
  Eigen::Matrix3Xd tmp_;
  Eigen::Matrix3d Jl_inv_;
  Eigen::Matrix<double, 6, 1> e6_;
  Eigen::Vector3d target_p_;
  Eigen::Matrix3d target_R_;
};

}  // namespace hqp::controller
