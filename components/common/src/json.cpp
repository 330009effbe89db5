#include "hqp_dds/json.hpp"

#include <nlohmann/json.hpp>

namespace hqp::dds {
namespace {

using Json = nlohmann::ordered_json;

Json j(const builtin_interfaces::msg::Time& t) { return {{"sec", t.sec()}, {"nanosec", t.nanosec()}}; }
Json j(const std::string& frame, const builtin_interfaces::msg::Time& t) {
  return {{"stamp", j(t)}, {"frame_id", frame}};
}
Json j(const std_msgs::msg::Header& h) { return j(h.frame_id(), h.stamp()); }
Json j(const geometry_msgs::msg::Vector3& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
Json j(const geometry_msgs::msg::Point& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
Json j(const geometry_msgs::msg::Quaternion& q) {
  return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}};
}
Json j(const geometry_msgs::msg::Pose& p) {
  return {{"position", j(p.position())}, {"orientation", j(p.orientation())}};
}
Json j(const geometry_msgs::msg::Twist& t) { return {{"linear", j(t.linear())}, {"angular", j(t.angular())}}; }

std::string dump(const Json& v) { return v.dump(-1, ' ', false, Json::error_handler_t::replace); }

}  // namespace

std::string to_json(const hqp_msgs::msg::RobotState& m) {
  Json v{{"header", j(m.header())}, {"seq", m.seq()}, {"name", m.name()},
         {"position", m.position()}, {"velocity", m.velocity()},
         {"has_free_flyer", m.has_free_flyer()}};
  if (m.has_free_flyer()) {
    v["base_pose"] = j(m.base_pose());
    v["base_twist"] = j(m.base_twist());
  }
  return dump(v);
}

std::string to_json(const hqp_msgs::msg::ConstraintBlock& m) {
  return dump(Json{{"id", m.id()}, {"header", j(m.header())}, {"state_seq", m.state_seq()},
                   {"level", m.level()}, {"level_name", m.level_name()}, {"rows", m.rows()},
                   {"cols", m.cols()}, {"J", m.J()}, {"lb", m.lb()}, {"ub", m.ub()},
                   {"row_names", m.row_names()}});
}

std::string to_json(const hqp_msgs::msg::JointVelocityCommand& m) {
  Json v{{"header", j(m.header())}, {"seq", m.seq()}, {"state_seq", m.state_seq()},
         {"mode", m.mode()}, {"name", m.name()}, {"velocity", m.velocity()},
         {"has_free_flyer", m.has_free_flyer()}};
  if (m.has_free_flyer()) v["base_twist"] = j(m.base_twist());
  return dump(v);
}

std::string to_json(const hqp_msgs::msg::SolverDiagnostics& m) {
  return dump(Json{{"header", j(m.header())}, {"seq", m.seq()}, {"state_seq", m.state_seq()},
                   {"status", m.status()}, {"status_text", m.status_text()},
                   {"solve_time", m.solve_time()}, {"cycle_time", m.cycle_time()},
                   {"iterations", m.iterations()}, {"active_set_size", m.active_set_size()},
                   {"level_names", m.level_names()}, {"level_rows", m.level_rows()},
                   {"level_slack_norms", m.level_slack_norms()},
                   {"rejected_blocks", m.rejected_blocks()}});
}

std::string to_json(const hqp_msgs::msg::TaskTarget& m) {
  return dump(Json{{"task", m.task()}, {"header", j(m.header())}, {"kind", m.kind()},
                   {"pose", j(m.pose())}, {"values", m.values()}});
}

std::string to_json(const sensor_msgs::msg::JointState& m) {
  return dump(Json{{"header", j(m.header())}, {"name", m.name()}, {"position", m.position()},
                   {"velocity", m.velocity()}, {"effort", m.effort()}});
}

}  // namespace hqp::dds
