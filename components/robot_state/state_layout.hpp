// Mapping between geometry's (q, v) vectors and the RobotState message. The message lists the
// actuated 1-dof joints in model order; the free flyer goes to base_pose (q[0..7): xyz, quaternion
// x y z w) and base_twist (v[0..6): linear, angular, in the base frame). Shared by robot_state
// (writes states) and collision (reads them), so both agree on the order by construction.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "hqp/geometry/model.hpp"
#include "hqp_msgs/msg/RobotState.h"

namespace hqp::components {

class StateLayout {
 public:
  explicit StateLayout(const geometry::Model& model);

  const std::vector<std::string>& joint_names() const { return names_; }
  bool free_flyer() const { return free_flyer_; }
  int nq() const { return nq_; }
  int nv() const { return nv_; }
  // Index in v of each message joint.
  const std::vector<int>& v_index() const { return idx_v_; }

  // Fills name, position, velocity, has_free_flyer, base_pose, base_twist (not header/seq).
  void to_message(const Eigen::VectorXd& q, const Eigen::VectorXd& v, hqp_msgs::msg::RobotState& m) const;

  // Reads q (size nq) and v (size nv) from a message. False, with *why, when the joint names or
  // sizes differ from the model, a value is not finite, or the base quaternion is not unit.
  bool from_message(const hqp_msgs::msg::RobotState& m, Eigen::VectorXd& q, Eigen::VectorXd& v,
                    std::string* why) const;

 private:
  std::vector<std::string> names_;
  std::vector<int> idx_q_, idx_v_;  // per message joint
  bool free_flyer_ = false;
  int nq_ = 0, nv_ = 0;
};

}  // namespace hqp::components
