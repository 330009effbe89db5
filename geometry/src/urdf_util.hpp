#pragma once
// Private helpers shared by the URDF readers (model.cpp, collision_model.cpp).
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <string>

namespace hqp::geometry {

/// Parses a URDF file; throws std::runtime_error naming the file when it is missing, unreadable
/// or malformed.
urdf::ModelInterfaceSharedPtr parseUrdfOrThrow(const std::string& urdf_path);

inline Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

}  // namespace hqp::geometry
