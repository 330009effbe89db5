#include "sim_robot.hpp"

#include <stdexcept>

namespace hqp::components {

SimulatedRobot::SimulatedRobot(const geometry::Model& model, const Eigen::VectorXd& q0, double dt)
    : model_(model), dt_(dt), q_(q0), v_(Eigen::VectorXd::Zero(model.nv)) {
  if (q0.size() != model.nq) throw std::invalid_argument("initial configuration has the wrong size");
}

void SimulatedRobot::write(const Eigen::VectorXd& v) {
  v_ = v;
  geometry::integrate(model_, q_, v_, dt_, q_);  // q_out may alias q
}

bool SimulatedRobot::read(JointSpaceState& state) {
  state.q = q_;
  state.v = v_;
  return true;
}

}  // namespace hqp::components
