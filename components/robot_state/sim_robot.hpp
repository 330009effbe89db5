// Simulation mode: a perfect velocity-controlled robot. Each write(v) integrates v over one
// nominal period dt with geometry::integrate (SE(3) exponential for the free flyer), so the
// published state after n cycles of a constant v is exactly q0 (+) n dt v, whatever the
// scheduling jitter of the host (a late cycle delays the state, it does not change it).
#pragma once

#include "hqp/geometry/model.hpp"
#include "robot_interface.hpp"

namespace hqp::components {

class SimulatedRobot : public RobotInterface {
 public:
  SimulatedRobot(const geometry::Model& model, const Eigen::VectorXd& q0, double dt);
  std::string name() const override { return "simulation"; }
  void write(const Eigen::VectorXd& v) override;
  bool read(JointSpaceState& state) override;

 private:
  const geometry::Model& model_;
  double dt_;
  Eigen::VectorXd q_, v_;
};

}  // namespace hqp::components
