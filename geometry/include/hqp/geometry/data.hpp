#pragma once
// Every buffer the kinematic algorithms need, sized once from a Model. Repeated calls of the
// algorithms in kinematics.hpp with the same Data do not allocate.

#include <Eigen/Core>
#include <vector>

#include "hqp/geometry/model.hpp"

namespace hqp::geometry {

struct Data {
  explicit Data(const Model& model);

  std::vector<Eigen::Isometry3d> X_WJ;   ///< joint frames in the world (after forwardKinematics)
  std::vector<Eigen::Isometry3d> X_WF;   ///< operational frames in the world
  std::vector<Eigen::Vector3d> axis_W;   ///< joint axes expressed in W (revolute, prismatic)

  Eigen::Vector3d p_WCom = Eigen::Vector3d::Zero();  ///< centre of mass in W (centerOfMass)
  Eigen::Matrix3Xd J_WCom;                            ///< 3 x nv CoM Jacobian, in W

  // Scratch of the CoM Jacobian: subtree mass and first moment sum(m_i p_WCi), in W.
  std::vector<double> subtree_mass;
  std::vector<Eigen::Vector3d> subtree_moment_W;
};

}  // namespace hqp::geometry
