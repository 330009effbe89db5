// The robot behind robot_state. robot_state's cycle is: write(v) the velocity to apply this
// cycle, then read() the state to publish. The simulation integrates v; a real-robot driver
// (relay mode, docs/components.md) sends v to the robot's controller and reads its encoders.
#pragma once

#include <Eigen/Core>
#include <string>

namespace hqp::components {

// Geometry's layout: q (nq) = [base xyz, quaternion x y z w (if free flyer); joints],
// v (nv) = [base twist in the base frame (if free flyer); joints].
struct JointSpaceState {
  Eigen::VectorXd q, v;
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  virtual std::string name() const = 0;
  // Called once per cycle with the velocity to apply (zero at rest). Must not block beyond
  // the cycle period; must not allocate (the loop is real-time).
  virtual void write(const Eigen::VectorXd& v) = 0;
  // The state after the last write. Returns false when the robot cannot give a valid state
  // (a driver fault); robot_state then stops publishing and exits with an error.
  virtual bool read(JointSpaceState& state) = 0;
};

}  // namespace hqp::components
