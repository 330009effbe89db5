// Tasks on single joint coordinates (private header of the core): posture, velocity
// minimisation, joint limits. Each row has one non-zero, so the solver treats the
// inequality ones as simple bounds.
#pragma once

#include <vector>

#include "hqp/geometry/joint_limits.hpp"
#include "hqp_controller/task.hpp"

namespace hqp::controller {

// The 1-dof joints a task acts on: model joint index, q index, v index.
struct JointRef {
  int joint, idx_q, idx_v;
};

// posture: e = q_j - q*_j for the selected joints (J v = -gain e).
class PostureTask final : public Task {
 public:
  // reference: nq configuration (used unless the reference is "initial").
  PostureTask(const TaskConfig& config, const geometry::Model& model, std::vector<JointRef> joints,
              Eigen::VectorXd reference, std::vector<std::pair<int, double>> overrides);
  int rows() const override { return static_cast<int>(joints_.size()); }
  std::string rowLabel(int i) const override;
  void captureInitial(const TaskContext& ctx) override;
  void compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lb,
               Eigen::Ref<Eigen::VectorXd> ub) override;
  void setTarget(const TargetUpdate& target) override;

 private:
  const geometry::Model& model_;
  std::vector<JointRef> joints_;
  Eigen::VectorXd reference_;                       // nq
  std::vector<std::pair<int, double>> overrides_;   // idx_q -> value, applied over the base
};

// velocity minimisation: v_j = 0 for the selected dofs (columns).
class VelocityTask final : public Task {
 public:
  VelocityTask(const TaskConfig& config, std::vector<int> columns, std::vector<std::string> labels);
  int rows() const override { return static_cast<int>(columns_.size()); }
  std::string rowLabel(int i) const override { return labels_[static_cast<size_t>(i)]; }
  void compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lb,
               Eigen::Ref<Eigen::VectorXd> ub) override;

 private:
  std::vector<int> columns_;
  std::vector<std::string> labels_;
};

// joint limits: max(k (q_min - q)/dt, -v_max) <= v_j <= min(k (q_max - q)/dt, v_max)
// (geometry::jointLimitBounds), one simple-bound row per actuated joint.
class JointLimitTask final : public Task {
 public:
  JointLimitTask(const TaskConfig& config, const geometry::Model& model);
  int rows() const override { return rows_; }
  std::string rowLabel(int i) const override { return labels_[static_cast<size_t>(i)]; }
  void compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lb,
               Eigen::Ref<Eigen::VectorXd> ub) override;

 private:
  geometry::JointLimitParams params_;
  std::vector<geometry::BoundRow> bounds_;  // reserved: compute() does not allocate
  std::vector<std::string> labels_;
  int rows_ = 0;
};

}  // namespace hqp::controller
