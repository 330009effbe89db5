// Validation of a JointVelocityCommand against the model: robot_state never clamps or reorders a
// command silently; a command that does not fit is refused with a reason to log.
#pragma once

#include <Eigen/Core>
#include <string>

#include "hqp_msgs/msg/JointVelocityCommand.h"
#include "state_layout.hpp"

namespace hqp::components {

// On success, v (size nv) = [base twist (6, if free flyer); joint velocities in state order];
// a hold command (mode 1) gives v = 0 whatever its payload. On failure returns false and sets
// *reason (stable text, so that repeated faults of one kind can be logged once).
bool command_to_velocity(const hqp_msgs::msg::JointVelocityCommand& cmd, const StateLayout& layout,
                         Eigen::VectorXd& v, std::string* reason);

}  // namespace hqp::components
