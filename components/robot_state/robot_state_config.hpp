// robot_state's settings: a JSON file (components/config/robot_state_*.json), then CLI flags.
// Relative paths in the file are relative to the file's folder. docs/components.md lists the keys.
#pragma once

#include <string>

namespace hqp::components {

struct RobotStateConfig {
  std::string mode = "simulation";  // the only robot interface built in (see robot_interface.hpp)
  std::string urdf;
  std::string srdf;                 // optional: initial posture by group_state name
  std::string initial_posture;      // group_state name; "" = neutral configuration
  bool free_flyer = false;
  double rate_hz = 1000.0;
  double command_timeout_ms = 20.0; // no command for this long: brought to rest
  double command_max_age_ms = 20.0; // a command answering an older state: not applied (command_policy.hpp)
  int joint_states_decimation = 0;  // publish the sensor_msgs mirror every N cycles; 0 = off
  double deadline_ms = 20.0;        // stream QoS of the state writer (docs/dds.md)
  double lease_ms = 50.0;
  double duration_s = 0.0;          // stop after this long; 0 = until SIGINT/SIGTERM
};

// Reads the keys present in `path` into cfg (others keep their value). Throws
// std::runtime_error naming the file and key on an unreadable file, unknown key or bad type.
void load_robot_state_config(const std::string& path, RobotStateConfig& cfg);

// A path relative to `base_file`'s folder (absolute paths and "" unchanged).
std::string resolve_relative(const std::string& base_file, const std::string& path);

}  // namespace hqp::components
