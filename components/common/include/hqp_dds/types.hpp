// The message types of the graph (generated from idl/ by fastddsgen) and their DDS type support.
#pragma once

#include "builtin_interfaces/msg/TimePubSubTypes.h"
#include "hqp_msgs/msg/ConstraintBlockPubSubTypes.h"
#include "hqp_msgs/msg/JointVelocityCommandPubSubTypes.h"
#include "hqp_msgs/msg/RobotStatePubSubTypes.h"
#include "hqp_msgs/msg/SolverDiagnosticsPubSubTypes.h"
#include "hqp_msgs/msg/TaskTargetPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace hqp::msg {
using RobotState = hqp_msgs::msg::RobotState;
using ConstraintBlock = hqp_msgs::msg::ConstraintBlock;
using JointVelocityCommand = hqp_msgs::msg::JointVelocityCommand;
using SolverDiagnostics = hqp_msgs::msg::SolverDiagnostics;
using TaskTarget = hqp_msgs::msg::TaskTarget;
using JointState = sensor_msgs::msg::JointState;

// JointVelocityCommand::mode
enum CommandMode : int32_t { kTrack = 0, kHold = 1 };
// TaskTarget::kind
enum TargetKind : int32_t { kPosition = 0, kOrientation = 1, kPose = 2, kValues = 3 };
}  // namespace hqp::msg

namespace hqp::dds {

// TypeSupportOf<Msg>::type is the generated TopicDataType of Msg.
template <class Msg> struct TypeSupportOf;
template <> struct TypeSupportOf<msg::RobotState> { using type = hqp_msgs::msg::RobotStatePubSubType; };
template <> struct TypeSupportOf<msg::ConstraintBlock> { using type = hqp_msgs::msg::ConstraintBlockPubSubType; };
template <> struct TypeSupportOf<msg::JointVelocityCommand> { using type = hqp_msgs::msg::JointVelocityCommandPubSubType; };
template <> struct TypeSupportOf<msg::SolverDiagnostics> { using type = hqp_msgs::msg::SolverDiagnosticsPubSubType; };
template <> struct TypeSupportOf<msg::TaskTarget> { using type = hqp_msgs::msg::TaskTargetPubSubType; };
template <> struct TypeSupportOf<msg::JointState> { using type = sensor_msgs::msg::JointStatePubSubType; };

}  // namespace hqp::dds
