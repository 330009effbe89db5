#include "state_layout.hpp"

#include <cmath>
#include <stdexcept>

namespace hqp::components {

StateLayout::StateLayout(const geometry::Model& model)
    : free_flyer_(model.free_flyer), nq_(model.nq), nv_(model.nv) {
  for (const geometry::Joint& j : model.joints) {
    if (j.type == geometry::JointType::kFreeFlyer) continue;
    if (j.nq != 1 || j.nv != 1) throw std::runtime_error("joint " + j.name + " is not a 1-dof joint");
    names_.push_back(j.name);
    idx_q_.push_back(j.idx_q);
    idx_v_.push_back(j.idx_v);
  }
}

void StateLayout::to_message(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                             hqp_msgs::msg::RobotState& m) const {
  if (m.name() != names_) m.name(names_);  // same names every cycle: copy once
  m.position().resize(names_.size());
  m.velocity().resize(names_.size());
  for (size_t i = 0; i < names_.size(); ++i) {
    m.position()[i] = q[idx_q_[i]];
    m.velocity()[i] = v[idx_v_[i]];
  }
  m.has_free_flyer(free_flyer_);
  if (free_flyer_) {
    auto& p = m.base_pose();
    p.position().x(q[0]); p.position().y(q[1]); p.position().z(q[2]);
    p.orientation().x(q[3]); p.orientation().y(q[4]); p.orientation().z(q[5]); p.orientation().w(q[6]);
    auto& t = m.base_twist();
    t.linear().x(v[0]); t.linear().y(v[1]); t.linear().z(v[2]);
    t.angular().x(v[3]); t.angular().y(v[4]); t.angular().z(v[5]);
  }
}

bool StateLayout::from_message(const hqp_msgs::msg::RobotState& m, Eigen::VectorXd& q,
                               Eigen::VectorXd& v, std::string* why) const {
  auto fail = [&](std::string text) {
    if (why != nullptr) *why = std::move(text);
    return false;
  };
  if (m.name() != names_) {
    if (m.name().size() != names_.size()) {
      return fail("state has " + std::to_string(m.name().size()) + " joints, the model " +
                  std::to_string(names_.size()));
    }
    for (size_t i = 0; i < names_.size(); ++i) {
      if (m.name()[i] != names_[i]) {
        return fail("state joint " + std::to_string(i) + " is '" + m.name()[i] + "', the model's '" +
                    names_[i] + "'");
      }
    }
  }
  if (m.position().size() != names_.size() || m.velocity().size() != names_.size()) {
    return fail("state has " + std::to_string(m.position().size()) + " positions and " +
                std::to_string(m.velocity().size()) + " velocities for " +
                std::to_string(names_.size()) + " joints");
  }
  if (m.has_free_flyer() != free_flyer_) {
    return fail(free_flyer_ ? "state has no free flyer, the model has one"
                            : "state has a free flyer, the model has none");
  }
  q.resize(nq_);
  v.resize(nv_);
  for (size_t i = 0; i < names_.size(); ++i) {
    q[idx_q_[i]] = m.position()[i];
    v[idx_v_[i]] = m.velocity()[i];
  }
  if (free_flyer_) {
    const auto& p = m.base_pose();
    q.head<7>() << p.position().x(), p.position().y(), p.position().z(), p.orientation().x(),
        p.orientation().y(), p.orientation().z(), p.orientation().w();
    const auto& t = m.base_twist();
    v.head<6>() << t.linear().x(), t.linear().y(), t.linear().z(), t.angular().x(), t.angular().y(),
        t.angular().z();
    const double norm = q.segment<4>(3).norm();
    // forwardKinematics uses the quaternion as given: refuse a non-unit one rather than guess.
    if (!(std::abs(norm - 1.0) < 1e-6)) return fail("base quaternion norm is " + std::to_string(norm));
  }
  if (!q.allFinite() || !v.allFinite()) return fail("state has a non-finite value");
  return true;
}

}  // namespace hqp::components
