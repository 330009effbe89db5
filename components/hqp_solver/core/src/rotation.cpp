#include "hqp_controller/rotation.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace hqp::controller {

namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}
}  // namespace

Eigen::Vector3d log3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d leftJacobianInverse(const Eigen::Vector3d& e) {
  const double theta = e.norm();
  const Eigen::Matrix3d S = skew(e);
  // Coefficient of [e]^2: 1/theta^2 - (1 + cos)/(2 theta sin); its series below 1e-4 rad.
  const double c = theta < 1e-4 ? 1.0 / 12.0 + theta * theta / 720.0
                                : 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() - 0.5 * S + c * S * S;
}

}  // namespace hqp::controller
