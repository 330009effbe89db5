#include "hqp/geometry/data.hpp"

namespace hqp::geometry {

Data::Data(const Model& model)
    : X_WJ(model.joints.size(), Eigen::Isometry3d::Identity()),
      X_WF(model.frames.size(), Eigen::Isometry3d::Identity()),
      axis_W(model.joints.size(), Eigen::Vector3d::UnitZ()),
      J_WCom(Eigen::Matrix3Xd::Zero(3, model.nv)),
      subtree_mass(model.joints.size(), 0.0),
      subtree_moment_W(model.joints.size(), Eigen::Vector3d::Zero()) {}

}  // namespace hqp::geometry
