// Conversions between the DDS messages (docs/dds.md) and the DDS-free core types.
#pragma once

#include <string>

#include "hqp_controller/controller.hpp"
#include "hqp_controller/task.hpp"
#include "hqp_dds/types.hpp"

namespace hqp::solver_node {

// Copies the block into `out`, reusing its storage (no allocation once capacities suffice).
void fromWire(const msg::ConstraintBlock& m, controller::ExternalBlock& out);

// A TaskTarget as a core target update; false (and *why) when its frame is not the world.
bool fromWire(const msg::TaskTarget& m, controller::TargetUpdate& out, std::string* why);

// Model q of a RobotState (wire joint order set on the controller beforehand).
void configurationFromWire(const controller::Controller& c, const msg::RobotState& s, Eigen::VectorXd& q);

// The command answering a state: velocities of the solve (mode track), or zeros (mode hold).
void fillCommand(const controller::Controller& c, const Eigen::VectorXd* u, std::uint64_t state_seq,
                 msg::JointVelocityCommand& cmd);

}  // namespace hqp::solver_node
