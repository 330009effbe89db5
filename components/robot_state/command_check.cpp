#include "command_check.hpp"

#include <cmath>

#include "hqp_dds/types.hpp"

namespace hqp::components {

bool command_to_velocity(const hqp_msgs::msg::JointVelocityCommand& cmd, const StateLayout& layout,
                         Eigen::VectorXd& v, std::string* reason) {
  auto fail = [&](std::string text) {
    if (reason != nullptr) *reason = std::move(text);
    return false;
  };
  v.setZero(layout.nv());
  if (cmd.mode() == msg::kHold) return true;
  if (cmd.mode() != msg::kTrack) return fail("unknown mode " + std::to_string(cmd.mode()));

  const auto& names = layout.joint_names();
  if (!cmd.name().empty() && cmd.name() != names) {
    if (cmd.name().size() != names.size()) {
      return fail("command names " + std::to_string(cmd.name().size()) + " joints, the model has " +
                  std::to_string(names.size()));
    }
    for (size_t i = 0; i < names.size(); ++i) {
      if (cmd.name()[i] != names[i]) {
        return fail("command joint " + std::to_string(i) + " is '" + cmd.name()[i] +
                    "', expected '" + names[i] + "'");
      }
    }
  }
  if (cmd.velocity().size() != names.size()) {
    return fail("command has " + std::to_string(cmd.velocity().size()) +
                " joint velocities, the model has " + std::to_string(names.size()) + " joints");
  }
  if (cmd.has_free_flyer() != layout.free_flyer()) {
    return fail(layout.free_flyer() ? "command has no base twist, the model has a free flyer"
                                    : "command has a base twist, the model has no free flyer");
  }
  if (layout.free_flyer()) {
    const auto& t = cmd.base_twist();
    v.head<6>() << t.linear().x(), t.linear().y(), t.linear().z(), t.angular().x(), t.angular().y(),
        t.angular().z();
  }
  for (size_t i = 0; i < names.size(); ++i) v[layout.v_index()[i]] = cmd.velocity()[i];
  if (!v.allFinite()) {
    v.setZero();
    return fail("command has a non-finite velocity");
  }
  return true;
}

}  // namespace hqp::components
