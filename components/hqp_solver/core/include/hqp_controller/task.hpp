// A built-in task: a fixed number of rows lb <= A v <= ub over the model's velocity vector,
// recomputed every cycle from the robot's own kinematics (forwardKinematics already done).
// Equality tasks impose the exponential decrease J v = -gain e (paper eq. 47).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "hqp/geometry/data.hpp"
#include "hqp/geometry/model.hpp"
#include "hqp/geometry/srdf.hpp"
#include "hqp_controller/stack_config.hpp"

namespace hqp::controller {

// A new target from the TaskTarget topic (DDS-free copy).
struct TargetUpdate {
  enum Kind { kPosition = 0, kOrientation = 1, kPose = 2, kValues = 3 };
  int kind = kPosition;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  std::vector<double> values;
};

// What a task reads at each cycle: the model, its kinematics at q, and q itself.
struct TaskContext {
  const geometry::Model& model;
  const geometry::Data& data;  // forwardKinematics and centerOfMassJacobian done at q
  const Eigen::VectorXd& q;
};

class Task {
 public:
  explicit Task(const TaskConfig& config) : config_(config) {}
  virtual ~Task() = default;

  const std::string& name() const { return config_.name; }
  const TaskConfig& config() const { return config_; }
  virtual int rows() const = 0;
  // Label of row i (row ids for the warm start, and readable problem dumps).
  virtual std::string rowLabel(int i) const = 0;
  // Takes the current value as target where the config says "initial" (first cycle only).
  virtual void captureInitial(const TaskContext&) {}
  // Writes the rows (A has rows() rows and nv columns). Must not allocate.
  virtual void compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lb,
                       Eigen::Ref<Eigen::VectorXd> ub) = 0;
  // Task error e of the last compute() (size rows() for equality tasks, empty otherwise).
  virtual const Eigen::VectorXd& error() const { return error_; }
  // Applies a target update; throws std::invalid_argument when the kind does not fit.
  virtual void setTarget(const TargetUpdate& target);

 protected:
  TaskConfig config_;
  Eigen::VectorXd error_;
};

// Builds the task of `config` for `model`. Throws ConfigError naming file, level, task and field
// (unknown frame, unknown joint, bad reference).
std::unique_ptr<Task> makeTask(const TaskConfig& config, const geometry::Model& model, const geometry::Srdf* srdf,
                               const std::string& file, const std::string& level);

}  // namespace hqp::controller
