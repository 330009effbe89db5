// One-line JSON text of each message type (hqp-topic echo, recorders). NaN/inf print as null.
#pragma once

#include <string>

#include "hqp_msgs/msg/ConstraintBlock.h"
#include "hqp_msgs/msg/JointVelocityCommand.h"
#include "hqp_msgs/msg/RobotState.h"
#include "hqp_msgs/msg/SolverDiagnostics.h"
#include "hqp_msgs/msg/TaskTarget.h"
#include "sensor_msgs/msg/JointState.h"

namespace hqp::dds {

std::string to_json(const hqp_msgs::msg::RobotState& m);
std::string to_json(const hqp_msgs::msg::ConstraintBlock& m);
std::string to_json(const hqp_msgs::msg::JointVelocityCommand& m);
std::string to_json(const hqp_msgs::msg::SolverDiagnostics& m);
std::string to_json(const hqp_msgs::msg::TaskTarget& m);
std::string to_json(const sensor_msgs::msg::JointState& m);

}  // namespace hqp::dds
