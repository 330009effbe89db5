#include "wire.hpp"

#include "hqp_dds/stamp.hpp"

namespace hqp::solver_node {

void fromWire(const msg::ConstraintBlock& m, controller::ExternalBlock& out) {
  out.id = m.id();
  out.state_seq = m.state_seq();
  out.level = m.level();
  out.level_name = m.level_name();
  out.rows = static_cast<int>(m.rows());
  out.cols = static_cast<int>(m.cols());
  out.J.assign(m.J().begin(), m.J().end());
  out.lb.assign(m.lb().begin(), m.lb().end());
  out.ub.assign(m.ub().begin(), m.ub().end());
  out.row_names.resize(m.row_names().size());
  for (size_t i = 0; i < m.row_names().size(); ++i) out.row_names[i] = m.row_names()[i];
}

bool fromWire(const msg::TaskTarget& m, controller::TargetUpdate& out, std::string* why) {
  const std::string& frame = m.header().frame_id();
  if (!frame.empty() && frame != "world") {
    if (why != nullptr) *why = "target frame '" + frame + "' (only the world frame, \"\" or \"world\", is handled)";
    return false;
  }
  out.kind = m.kind();
  const auto& p = m.pose().position();
  const auto& o = m.pose().orientation();
  out.position = Eigen::Vector3d(p.x(), p.y(), p.z());
  out.orientation = Eigen::Quaterniond(o.w(), o.x(), o.y(), o.z());
  out.values = m.values();
  return true;
}

void configurationFromWire(const controller::Controller& c, const msg::RobotState& s, Eigen::VectorXd& q) {
  const auto& p = s.base_pose().position();
  const auto& o = s.base_pose().orientation();
  const double position[3] = {p.x(), p.y(), p.z()};
  const double quaternion[4] = {o.x(), o.y(), o.z(), o.w()};
  c.configurationFromWire(position, quaternion, s.position(), q);
}

void fillCommand(const controller::Controller& c, const Eigen::VectorXd* u, std::uint64_t state_seq,
                 msg::JointVelocityCommand& cmd) {
  cmd.header().stamp(dds::now_stamp());
  cmd.state_seq(state_seq);
  cmd.mode(u != nullptr ? msg::kTrack : msg::kHold);
  cmd.has_free_flyer(c.model().free_flyer);
  double base[6] = {0, 0, 0, 0, 0, 0};
  if (u != nullptr) {
    c.velocityToWire(*u, cmd.velocity(), base);
  } else {
    cmd.velocity().assign(c.wireJointNames().size(), 0.0);
  }
  cmd.base_twist().linear().x(base[0]);
  cmd.base_twist().linear().y(base[1]);
  cmd.base_twist().linear().z(base[2]);
  cmd.base_twist().angular().x(base[3]);
  cmd.base_twist().angular().y(base[4]);
  cmd.base_twist().angular().z(base[5]);
}

}  // namespace hqp::solver_node
