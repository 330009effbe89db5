// Topic names of the graph: "rt/" + namespace + "/" + base, the ROS 2 convention, so that
// ROS 2 tools show rt/talos/robot_state as /talos/robot_state.
#pragma once

#include <string>
#include <string_view>

namespace hqp::dds {

namespace topics {
inline constexpr std::string_view robot_state = "robot_state";              // hqp_msgs RobotState
inline constexpr std::string_view joint_states = "joint_states";            // sensor_msgs JointState
inline constexpr std::string_view constraint_blocks = "constraint_blocks";  // hqp_msgs ConstraintBlock
inline constexpr std::string_view joint_velocity_command = "joint_velocity_command";
inline constexpr std::string_view solver_diagnostics = "solver_diagnostics";
inline constexpr std::string_view task_targets = "task_targets";            // hqp_msgs TaskTarget
}  // namespace topics

// A namespace is empty or segments of [A-Za-z0-9_] separated by single '/', with no leading or
// trailing '/'. On failure, *why (if given) says what is wrong.
bool valid_namespace(std::string_view ns, std::string* why = nullptr);

// "rt/<ns>/<base>" ("rt/<base>" when ns is empty). Precondition: valid_namespace(ns).
std::string topic_name(std::string_view ns, std::string_view base);

}  // namespace hqp::dds
