// The stack definition of hqp_solver (a JSON file, format in components/hqp_solver/README.md):
// robot, control period, solver options, timing mode, and the levels in priority order with
// their tasks. Parsing checks everything it can without the robot model; names of frames and
// joints are checked when the controller builds the tasks against the model.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hqp/options.hpp"

namespace hqp::controller {

/// Largest max_rows of an external task (its block and the solver are sized for it).
inline constexpr int kMaxExternalRows = 20000;

// A bad stack file. what() reads "FILE: level 'L' task 'T' field 'F': problem".
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class TaskType { kPosition, kOrientation, kPose, kCom, kPosture, kJointLimits, kVelocity, kExternal };
const char* toString(TaskType t);

enum class TimingMode {
  kLatest,       // real time: newest block whose age is within its deadline
  kSynchronous,  // wait (with a timeout) for the blocks computed from the current state
};

// What happens to a block whose id no external task of the stack lists.
enum class UnlistedBlocks {
  kReject,       // ids not in the stack are rejected ("not in the stack")
  kAsPublished,  // ids not in the stack go to the level they name (index or name)
};

struct TaskConfig {
  std::string name;        // unique in the stack; the TaskTarget key
  TaskType type = TaskType::kPosition;
  double gain = 1.0;       // lambda [1/s] of J v = -lambda e
  double weight = 1.0;     // scales the task's rows inside its level

  // position / orientation / pose
  std::string frame;
  // Selected axes: position x y z (indices 0-2), orientation rx ry rz (3-5); CoM x y z (0-2).
  std::vector<int> axes;
  // Target: "initial" (the first state the controller sees) unless given.
  bool target_initial = true;
  std::array<double, 3> target_position{0, 0, 0};
  std::array<double, 4> target_quaternion{0, 0, 0, 1};  // x y z w

  // posture: reference from an SRDF group state, explicit values, or initial; joint subset.
  std::string reference_state;                             // e.g. "half_sitting"
  std::vector<std::pair<std::string, double>> reference_values;  // joint -> value (overrides)
  std::vector<std::string> joints;                         // posture / velocity subset (empty: all)
  bool include_base = true;                                // velocity: also the 6 free-flyer dofs

  // joint_limits
  double k = 0.5;
  double dt = 0;                  // 0: the stack's control_period
  bool velocity_limits = true;

  // external
  std::string block_id;           // ConstraintBlock id (default: the task name)
  bool required = false;          // missing/stale/rejected -> hold command
  double deadline_s = 0;          // 0: timing.block_deadline
  int max_rows = 64;              // rows reserved for the block (grows if exceeded), <= kMaxExternalRows
};

struct LevelConfig {
  std::string name;
  std::vector<TaskConfig> tasks;
};

struct TimingConfig {
  TimingMode mode = TimingMode::kLatest;
  double sync_timeout_s = 0.05;    // synchronous: longest wait for the blocks of one state
  double block_deadline_s = 0.02;  // default deadline of an external block's age
  double state_deadline_s = 0.1;   // no state for this long: the command stream pauses
};

struct StackConfig {
  std::string file;               // where it was read from (messages), "" for a string
  std::string urdf, srdf;         // absolute, or relative to the stack file's folder
  bool free_flyer = true;
  double control_period = 0.001;  // [s] used by joint limits (k (q_max - q)/dt)
  SolverOptions solver;
  TimingConfig timing;
  UnlistedBlocks unlisted = UnlistedBlocks::kReject;
  std::vector<LevelConfig> levels;

  // Index of a level by name, -1 if none.
  int levelIndex(const std::string& name) const;
};

StackConfig loadStackConfig(const std::string& path);
// `origin` names the text in messages and resolves relative paths (its folder).
StackConfig parseStackConfig(const std::string& json_text, const std::string& origin);

}  // namespace hqp::controller
