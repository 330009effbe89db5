// Stack texts on TALOS for the hqp_solver core tests (robots from geometry/robots).
#pragma once

#include <string>

#include "hqp/geometry/kinematics.hpp"
#include "hqp/geometry/srdf.hpp"
#include "hqp_controller/stack_config.hpp"

namespace hqp::test {

inline std::string talosUrdf() { return std::string(HQP_GEOMETRY_ROBOTS_DIR) + "/talos/talos_reduced.urdf"; }
inline std::string talosSrdf() { return std::string(HQP_GEOMETRY_ROBOTS_DIR) + "/talos/talos.srdf"; }

// A stack file text: the TALOS robot and the given levels (a JSON array).
inline std::string talosStack(const std::string& levels, const std::string& extra = "") {
  return "{\"robot\": {\"urdf\": \"" + talosUrdf() + "\", \"srdf\": \"" + talosSrdf() +
         "\", \"free_flyer\": true}, \"control_period\": 0.005, " + extra + " \"levels\": " + levels + "}";
}

inline controller::StackConfig talosConfig(const std::string& levels, const std::string& extra = "") {
  return controller::parseStackConfig(talosStack(levels, extra), "test_stack.json");
}

}  // namespace hqp::test
