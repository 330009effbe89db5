#include "hqp_dds/samples.hpp"

#include <cmath>
#include <limits>

#include "hqp_dds/stamp.hpp"

namespace hqp::dds::samples {
namespace {

const std::vector<std::string> kJoints = {"arm_1_joint", "arm_2_joint", "arm_3_joint"};

std_msgs::msg::Header header(const char* frame) {
  std_msgs::msg::Header h;
  h.stamp(now_stamp());
  h.frame_id(frame);
  return h;
}

double s(uint64_t seq, double k) { return std::sin(0.01 * static_cast<double>(seq) + k); }

}  // namespace

hqp_msgs::msg::RobotState robot_state(uint64_t seq) {
  hqp_msgs::msg::RobotState m;
  m.header(header("world"));
  m.seq(seq);
  m.name(kJoints);
  m.position({s(seq, 0.0), s(seq, 1.0), s(seq, 2.0)});
  m.velocity({s(seq, 0.5), s(seq, 1.5), s(seq, 2.5)});
  m.has_free_flyer(true);
  m.base_pose().position().x(0.001 * static_cast<double>(seq));
  m.base_pose().position().z(1.0);
  m.base_pose().orientation().w(1.0);
  m.base_twist().linear().x(0.1);
  m.base_twist().angular().z(s(seq, 3.0));
  return m;
}

sensor_msgs::msg::JointState joint_state(uint64_t seq) {
  sensor_msgs::msg::JointState m;
  m.header(header(""));
  m.name(kJoints);
  m.position({s(seq, 0.0), s(seq, 1.0), s(seq, 2.0)});
  m.velocity({s(seq, 0.5), s(seq, 1.5), s(seq, 2.5)});
  return m;
}

hqp_msgs::msg::ConstraintBlock constraint_block(uint64_t seq, const std::string& id) {
  hqp_msgs::msg::ConstraintBlock m;
  m.id(id);
  m.header(header("world"));
  m.state_seq(seq);
  m.level(1);
  m.rows(2);
  m.cols(9);
  std::vector<double> J(18, 0.0);
  for (size_t c = 0; c < 9; ++c) {
    J[c] = s(seq, static_cast<double>(c));
    J[9 + c] = -J[c];
  }
  m.J(J);
  m.lb({-0.1 * static_cast<double>(seq % 7), -std::numeric_limits<double>::infinity()});
  m.ub({std::numeric_limits<double>::infinity(), 0.5});
  m.row_names({"arm_3_link:torso_link", "arm_3_link:obstacle_0"});
  return m;
}

hqp_msgs::msg::JointVelocityCommand joint_velocity_command(uint64_t seq) {
  hqp_msgs::msg::JointVelocityCommand m;
  m.header(header(""));
  m.seq(seq);
  m.state_seq(seq > 0 ? seq - 1 : 0);
  m.mode(0);
  m.name(kJoints);
  m.velocity({0.1 * s(seq, 0.0), 0.1 * s(seq, 1.0), 0.1 * s(seq, 2.0)});
  m.has_free_flyer(true);
  m.base_twist().linear().y(0.01 * s(seq, 4.0));
  return m;
}

hqp_msgs::msg::SolverDiagnostics solver_diagnostics(uint64_t seq) {
  hqp_msgs::msg::SolverDiagnostics m;
  m.header(header(""));
  m.seq(seq);
  m.state_seq(seq);
  m.status(0);
  m.status_text("solved");
  m.solve_time(1e-4 * (1.0 + 0.5 * s(seq, 0.0)));
  m.cycle_time(2e-4);
  m.iterations(static_cast<uint32_t>(seq % 5));
  m.active_set_size(static_cast<uint32_t>(seq % 3));
  m.level_names({"feet", "com", "hand", "posture"});
  m.level_rows({12, 3, 6, 32});
  m.level_slack_norms({0.0, 1e-9, 0.01 * s(seq, 1.0) * s(seq, 1.0), 0.3});
  if (seq % 10 == 0) m.rejected_blocks({"collision: lb > ub at row 3"});
  return m;
}

hqp_msgs::msg::TaskTarget task_target(uint64_t seq, const std::string& task) {
  hqp_msgs::msg::TaskTarget m;
  m.task(task);
  m.header(header("world"));
  m.kind(2);
  m.pose().position().x(0.4 + 0.001 * static_cast<double>(seq));
  m.pose().position().y(-0.3);
  m.pose().position().z(1.1);
  m.pose().orientation().w(1.0);
  return m;
}

}  // namespace hqp::dds::samples
