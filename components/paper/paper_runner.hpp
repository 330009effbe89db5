// The humanoid experiment of Escande, Mansard & Wieber (ICRA 2010, Sec. XII) run offline, in
// one process, on TALOS: the stack of a stack file (components/hqp_solver/README.md), a target
// schedule (scenario file), the hqp_controller core for the task rows and the solve, the
// geometry library for the self-collision dampers, and q integrated here. No DDS.
//
//   Scenario s = loadScenario("components/config/paper_scenario.json");
//   RunOptions o;  o.mode = SolverMode::kWarm;  o.stage_costs = true;
//   RunOutput out = runScenario(s, o);   // one StepRecord per control step
//
// Scenario file (JSON; relative paths are relative to the file):
//   {"stack": "paper_talos_stack.json", "initial_posture": "half_sitting", "steps": 14000,
//    "control_period": 0.001,                       (optional: overrides the stack's)
//    "targets": [{"step": 0, "task": "right_hand", "position": [x,y,z], "quaternion": [x,y,z,w]}, ...],
//    "self_collision": {"task": "self_collision", "d_i": 0.05, "d_s": 0.005, "xi": 1.0,
//                       "d_inc": 0.19 (optional: rows up to this distance, geometry::DamperParams),
//                       "log_margin": 0.3, "watch": ["arm_right", "gripper_right", "wrist_right"],
//                       "exclude_within": ["gripper_right", "gripper_left"],
//                       "damper_rows": "plane", "max_rows_per_pair": 4}}
// "self_collision" (optional): the damper rows of the SRDF-filtered self pairs closer than d_i
// are the block of the stack's external task `task` (its level is the stack's choice); the
// minimum distance over all pairs, and over the pairs with a body whose name starts with a
// `watch` prefix, is logged at every step (pairs within log_margin; farther: log_margin).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hqp/geometry/distance.hpp"
#include "hqp/result.hpp"
#include "hqp_controller/stack_config.hpp"
#include "hqp_controller/task.hpp"

namespace hqp::paper {

struct TargetEvent {
  int step = 0;
  std::string task;
  controller::TargetUpdate update;
};

struct CollisionSpec {
  bool enabled = false;
  std::string task = "self_collision";  // external task of the stack that takes the block
  geometry::DamperParams params;
  double log_margin = 0.3;              // distances logged up to this (m)
  std::vector<std::string> watch = {"arm_right", "gripper_right", "wrist_right"};
  // Pairs left out (no damper row, not logged): both bodies on the same joint (constant distance,
  // J_d = 0), and pairs whose two bodies start with the same one of these prefixes.
  std::vector<std::string> exclude_within = {"gripper_right", "gripper_left"};
  // Damper rows: true ("damper_rows": "plane", default) one row per guest vertex near the
  // supporting plane of the pair (geometry::fillPlaneDamperRows: keeps d >= d_s where the closest
  // features are not unique); false ("witness") the single J_d row per pair (fillDamperRows), which
  // let the arm reach 3.0 mm for d_s = 5 mm (docs/paper-reproduction.md).
  bool plane_rows = true;
  geometry::PlaneDamperOptions plane;  // "max_rows_per_pair"
};

struct Scenario {
  std::string file;
  std::string stack_file;
  controller::StackConfig stack;
  std::string initial_posture = "half_sitting";
  int steps = 14000;
  std::string hand_task = "right_hand";  // the reaching task (logged as hand)
  std::vector<TargetEvent> targets;
  CollisionSpec collision;
};

// Throws std::runtime_error naming the file and the field.
Scenario loadScenario(const std::string& path);

// Which solver drives the loop (paper Fig. 1's three variants, plus the cascade baseline).
enum class SolverMode {
  kWarm,     // HCOD, level and time warm start ("warm start")
  kStage,    // HCOD, level warm start only ("stage to stage")
  kScratch,  // HCOD, no warm start ("from scratch")
  kCascade,  // CascadeSolver: every level a dense QP solved from scratch
};
const char* toString(SolverMode m);
SolverMode solverModeFromString(const std::string& s);  // throws std::invalid_argument

struct RunOptions {
  SolverMode mode = SolverMode::kWarm;
  int steps = -1;             // -1: the scenario's
  bool stage_costs = false;   // Fig. 1: time the stacks truncated to 1..K levels, every mode
  bool equality_costs = false;  // the equality-only hierarchy (no joint limits): HCOD vs SVD vs COD
  bool keep_q = true;         // StepRecord::q
  bool compare_cold = false;  // also solve every step's problem cold: StepRecord::cold_du
  // Called with every step's assembled problem before it is solved (hqp-paper --problems: the
  // closed loop's problems for hqp-bench --file and hqp-solve).
  std::function<void(int step, const Problem&)> on_problem;
};

// Names of the stage-cost series, in StepRecord::stage_us order: mode m, stage k at [m * K + k].
extern const char* const kStageSeries[4];  // scratch, stage, warm, cascade

struct StepRecord {
  int step = 0;
  double t = 0;
  Eigen::VectorXd q;                  // before the step (model q)
  std::vector<double> task_error;     // ||e|| per equality task (RunOutput::task_names)
  double hand_position_error = 0;     // the pose task's position / orientation part
  double hand_orientation_error = 0;
  std::vector<double> slack;          // ||w_k|| per level
  int active_inequalities = 0;        // active rows that are not equalities
  std::string active_rows;            // "level:row:side" (side l/u) separated by spaces
  int iterations = 0;
  Status status = Status::Optimal;
  SolveTimings timings;
  double wall_us = 0;                 // solve() as measured around the call
  double min_distance = 0;            // all pairs (self_collision variant; else 0)
  double min_distance_watch = 0;      // pairs with a watched body
  int collision_rows = 0;
  std::vector<double> stage_us;       // stage_costs: 4 series x K cumulative totals
  std::vector<double> stage_warm_us;  // stage_costs: warm start part of the "warm" series
  std::vector<double> equality_us;    // equality_costs: hcod, svd, cod (wall, us)
  double cold_du = 0;                 // compare_cold: max |u - u_cold| on this step's problem
  double cold_dw = 0;                 // compare_cold: max |w - w_cold| over the levels above the last
  double max_limit_excess = 0;        // max over joints of q - q_max, q_min - q (after the step)
};

struct RunOutput {
  std::vector<std::string> task_names;   // equality tasks with errors
  std::vector<std::string> level_names;
  std::vector<std::string> joint_names;  // 1-dof joints (q columns after the base)
  std::vector<int> joint_idx_q;
  std::vector<double> joint_min, joint_max;
  std::string hand_task;                 // scenario.hand_task
  int hand_index = -1;                   // in task_names
  std::vector<StepRecord> steps;
  Eigen::VectorXd final_q;
  double final_hand_error = 0;
};

RunOutput runScenario(const Scenario& scenario, const RunOptions& options);

// Files of one run: steps.csv (one line per step), and with stage/equality costs the medians in
// summary.json and fig1.dat. Returns the summary JSON text.
std::string writeOutputs(const Scenario& scenario, const RunOptions& options, const RunOutput& out,
                         const std::string& dir);

}  // namespace hqp::paper
