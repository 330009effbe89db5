// robot_state's real-time loop: every period, pick the velocity (latest accepted command, or
// zero when it arrived longer ago than the command timeout, answers a state older than the
// command age limit, or asks to hold: command_policy.hpp), write it to the robot,
// read the state back and publish it. Logs only on changes of the command status.
#pragma once

#include <array>
#include <cstdint>

#include "command_input.hpp"
#include "command_policy.hpp"
#include "hqp_dds/endpoints.hpp"
#include "robot_interface.hpp"
#include "robot_state_config.hpp"
#include "state_layout.hpp"

namespace hqp::components {

struct LoopStats {
  uint64_t cycles = 0;
  uint64_t missed = 0;      // deadlines missed (timed_loop.hpp)
  uint64_t rest_events = 0; // times the robot was brought to rest for lack of commands
  uint64_t stale_events = 0; // times it was brought to rest for a command answering too old a state
  bool robot_fault = false; // RobotInterface::read failed
  // Age of the applied tracking command in states (this state's seq - the command's
  // state_seq): [a] counts cycles of age a, the last entry every age >= its index.
  std::array<uint64_t, 65> command_age{};
};

LoopStats run_control_loop(const RobotStateConfig& cfg, const StateLayout& layout,
                           RobotInterface& robot, const CommandInput& commands,
                           dds::Writer<msg::RobotState>& state_writer,
                           dds::Writer<msg::JointState>* joint_states_writer);

}  // namespace hqp::components
