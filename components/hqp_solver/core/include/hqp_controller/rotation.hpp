// Orientation error of frame tasks: e = log(R R*^T) in the world, and the matrix that maps the
// world angular velocity to de/dt (inverse left Jacobian of SO(3)), so that the orientation
// rows are exact derivatives of e, not only near the target.
#pragma once

#include <Eigen/Core>

namespace hqp::controller {

// Rotation vector (axis * angle, angle in [0, pi]) of R.
Eigen::Vector3d log3(const Eigen::Matrix3d& R);

// de/dt = leftJacobianInverse(e) * omega, for R(t) = exp(e(t)) with dR/dt = [omega] R.
Eigen::Matrix3d leftJacobianInverse(const Eigen::Vector3d& e);

}  // namespace hqp::controller
