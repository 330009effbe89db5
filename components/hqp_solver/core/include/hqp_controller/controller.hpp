// The DDS-free core of hqp_solver: the stack of a StackConfig built against the robot model,
// the problem assembly of each control cycle (built-in task rows + external blocks) and the
// solve with time warm start.
//
//   Controller c(loadStackConfig("talos_stack.json"));
//   c.setConfiguration(q);                  // model q (or configurationFromWire)
//   const hqp::Problem& p = c.assemble(ext); // ext: the usable external blocks
//   const hqp::Result& r = c.solve();        // r.u: model velocity order
//
// Variables are ordered as the model's v internally; the wire order (docs/dds.md: base twist,
// then joints in the RobotState order) is mapped at the boundary by the WireOrder.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "hqp/geometry/data.hpp"
#include "hqp/geometry/model.hpp"
#include "hqp/geometry/srdf.hpp"
#include "hqp/hcod_solver.hpp"
#include "hqp/problem.hpp"
#include "hqp_controller/external_block.hpp"
#include "hqp_controller/stack_config.hpp"
#include "hqp_controller/task.hpp"

namespace hqp::controller {

// An external task of the stack (one per ConstraintBlock id it expects).
struct ExternalSlot {
  std::string id;
  std::string task;  // task name in the stack
  int level = 0;
  bool required = false;
  double deadline_s = 0.02;
  int max_rows = 64;
};

// What assemble() puts in the problem besides the built-in rows: per slot a block or nullptr,
// and blocks of ids the stack does not list, at the level they named (unlisted_blocks:
// as_published).
struct ExternalInput {
  std::vector<const ExternalBlock*> slots;  // size externals().size(); nullptr: left out
  std::vector<std::pair<int, const ExternalBlock*>> extras;
};

class Controller {
 public:
  explicit Controller(StackConfig config);
  ~Controller();

  const StackConfig& config() const { return config_; }
  const geometry::Model& model() const { return *model_; }
  int nv() const { return model_->nv; }
  const std::vector<ExternalSlot>& externals() const { return slots_; }
  int levelCount() const { return static_cast<int>(problem_.levels.size()); }

  // Wire order of the joints (RobotState.name). Throws std::invalid_argument naming the joint
  // when a name is unknown or a 1-dof joint of the model is missing. Default: the model order.
  void setWireJointOrder(const std::vector<std::string>& names);
  bool wireOrderIs(const std::vector<std::string>& names) const { return names == wire_names_; }
  const std::vector<std::string>& wireJointNames() const { return wire_names_; }
  // wireToModel()[c]: model velocity index of wire column c.
  const std::vector<int>& wireToModel() const { return wire_to_model_; }

  // Fills the model q from a state on the wire (base pose x y z, quaternion x y z w).
  void configurationFromWire(const double base_position[3], const double base_quaternion[4],
                             const std::vector<double>& joint_positions, Eigen::VectorXd& q) const;
  // Model velocity u -> wire joint velocities and base twist (6, when the model has a base).
  void velocityToWire(const Eigen::VectorXd& u, std::vector<double>& joint_velocities, double base_twist[6]) const;

  void setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q);
  const Eigen::VectorXd& configuration() const { return q_; }

  // Kinematics at the current configuration, targets "initial" captured at the first call,
  // every built-in task's rows, and the given external blocks (columns mapped to the model
  // order). Level buffers are resized only when a level's row count changes.
  const Problem& assemble(const ExternalInput& input);
  const Problem& problem() const { return problem_; }
  const Result& solve();
  const Result& result() const { return *result_; }
  void resetWarmStart() { solver_.reset(); }
  HcodSolver& solver() { return solver_; }

  // Tasks by name (nullptr if unknown), their level, and a target update (throws
  // std::invalid_argument for an unknown task or a target kind it does not take).
  Task* task(const std::string& name);
  int levelOfTask(const std::string& name) const;
  void setTarget(const std::string& task, const TargetUpdate& target);
  // Rows of the built-in tasks of a level (for tests and dumps).
  std::vector<std::string> rowLabels(int level) const;

  geometry::Data& data() { return *data_; }

 private:
  // One piece of a level: a built-in task or an external slot, in config order.
  struct Segment {
    Task* task = nullptr;  // built-in
    int slot = -1;         // external
    std::vector<std::int64_t> ids;  // built-in row ids
  };
  void copyBlock(const ExternalBlock& b, Level& level, int offset);
  /// Sizes the solver for the largest problem of the stack (every external block at its
  /// max_rows), at construction rather than in the control loop.
  void reserveSolver();

  StackConfig config_;
  std::unique_ptr<geometry::Model> model_;
  std::unique_ptr<geometry::Data> data_;
  geometry::Srdf srdf_;
  std::vector<std::unique_ptr<Task>> tasks_;
  std::vector<std::vector<Segment>> segments_;  // per level
  std::vector<ExternalSlot> slots_;
  bool needs_com_ = false;
  bool initial_captured_ = false;

  std::vector<std::string> wire_names_;
  std::vector<int> wire_to_model_;        // wire column -> model column
  std::vector<int> wire_joint_to_idx_q_;  // wire joint -> model q index

  Eigen::VectorXd q_;
  Problem problem_;
  HcodSolver solver_;
  const Result* result_ = nullptr;
};

}  // namespace hqp::controller
