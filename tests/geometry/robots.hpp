#pragma once
// Shared test helpers: the shipped robots and finite differences.
#include <filesystem>
#include <string>
#include <vector>

#include "hqp/geometry/model.hpp"

namespace hqp::geometry::test {

struct RobotFiles {
  std::string name, urdf, srdf;
  bool free_flyer;
};

inline std::string robotsDir() { return HQP_ROBOTS_DIR; }
inline std::string dataDir() { return HQP_GEOMETRY_TEST_DATA; }

/// Folder of iCub (only shipped in ../shared/robots, not copied to geometry/robots): the robots
/// folder if it has iCub, else ../shared/robots. Empty when neither has it.
inline std::string icubDir() {
  for (const std::string& dir : {robotsDir() + "/icub", std::string(HQP_SHARED_ROBOTS_DIR) + "/icub"})
    if (std::filesystem::exists(dir + "/icub.urdf")) return dir;
  return "";
}

/// Every shipped robot whose files exist (all four with ../shared/robots).
inline std::vector<RobotFiles> shippedRobots() {
  const std::string r = robotsDir() + "/";
  std::vector<RobotFiles> all = {
      {"talos", r + "talos/talos_reduced.urdf", r + "talos/talos.srdf", true},
      {"icub", r + "icub/icub.urdf", r + "icub/icub.srdf", true},
      {"panda", r + "panda/panda.urdf", r + "panda/panda.srdf", false},
      {"panda_collision", r + "panda/panda_collision.urdf", r + "panda/panda.srdf", false},
      {"ur5", r + "ur5/ur5_robot.urdf", r + "ur5/ur5.srdf", false},
  };
  std::vector<RobotFiles> out;
  for (auto& f : all)
    if (std::filesystem::exists(f.urdf)) out.push_back(f);
  return out;
}

/// Small rotation vector of R (log map), for finite differences.
inline Eigen::Vector3d logRotation(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// q (+) eps e_i.
inline Eigen::VectorXd perturb(const Model& model, const Eigen::VectorXd& q, int i, double eps) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv);
  v[i] = 1.0;
  Eigen::VectorXd out(model.nq);
  integrate(model, q, v, eps, out);
  return out;
}

}  // namespace hqp::geometry::test
