#include "robot_state_config.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "hqp_cli/parse.hpp"

namespace hqp::components {

std::string resolve_relative(const std::string& base_file, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(base_file).parent_path() / path).lexically_normal().string();
}

void load_robot_state_config(const std::string& path, RobotStateConfig& cfg) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read config " + path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  // An unknown key is a typo: refuse it rather than run with a default the user did not want.
  static const std::set<std::string> known = {
      "mode", "urdf", "srdf", "initial_posture", "free_flyer", "rate_hz", "command_timeout_ms",
      "command_max_age_ms", "joint_states_decimation", "deadline_ms", "lease_ms", "duration_s", "comment"};
  for (const auto& [key, value] : j.items()) {
    if (known.count(key) == 0) throw std::runtime_error(path + ": unknown key '" + key + "'");
  }
  try {
    cfg.mode = j.value("mode", cfg.mode);
    if (j.contains("urdf")) cfg.urdf = resolve_relative(path, j["urdf"].get<std::string>());
    if (j.contains("srdf")) cfg.srdf = resolve_relative(path, j["srdf"].get<std::string>());
    cfg.initial_posture = j.value("initial_posture", cfg.initial_posture);
    cfg.free_flyer = j.value("free_flyer", cfg.free_flyer);
    cfg.rate_hz = j.value("rate_hz", cfg.rate_hz);
    cfg.command_timeout_ms = j.value("command_timeout_ms", cfg.command_timeout_ms);
    cfg.command_max_age_ms = j.value("command_max_age_ms", cfg.command_max_age_ms);
    if (j.contains("joint_states_decimation")) {
      // As a number first: read as an int, 2.5 became 2 and 1e30 was undefined.
      const double d = j["joint_states_decimation"].get<double>();
      const std::string problem = hqp::cli::whole_problem(d, 0, 1e9);
      if (!problem.empty()) throw std::runtime_error(path + ": joint_states_decimation " + problem);
      cfg.joint_states_decimation = static_cast<int>(d);
    }
    cfg.deadline_ms = j.value("deadline_ms", cfg.deadline_ms);
    cfg.lease_ms = j.value("lease_ms", cfg.lease_ms);
    cfg.duration_s = j.value("duration_s", cfg.duration_s);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace hqp::components
