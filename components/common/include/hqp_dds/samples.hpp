// Deterministic example messages (sample number `seq`), for hqp-test-pub and the tests. Every
// value depends on seq, so a reader can check what it received. The robot: 3 joints on a free
// flyer (9 velocity variables).
#pragma once

#include <cstdint>
#include <string>

#include "hqp_msgs/msg/ConstraintBlock.h"
#include "hqp_msgs/msg/JointVelocityCommand.h"
#include "hqp_msgs/msg/RobotState.h"
#include "hqp_msgs/msg/SolverDiagnostics.h"
#include "hqp_msgs/msg/TaskTarget.h"
#include "sensor_msgs/msg/JointState.h"

namespace hqp::dds::samples {

hqp_msgs::msg::RobotState robot_state(uint64_t seq);
sensor_msgs::msg::JointState joint_state(uint64_t seq);
// key: the block id; 2 rows of 9 columns at level 1.
hqp_msgs::msg::ConstraintBlock constraint_block(uint64_t seq, const std::string& id = "example");
hqp_msgs::msg::JointVelocityCommand joint_velocity_command(uint64_t seq);
hqp_msgs::msg::SolverDiagnostics solver_diagnostics(uint64_t seq);
// key: the task name; a pose target.
hqp_msgs::msg::TaskTarget task_target(uint64_t seq, const std::string& task = "example");

}  // namespace hqp::dds::samples
