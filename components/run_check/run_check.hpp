// Checks of robot states against the model, for the integration tests and the demo summary:
// joint-limit violation, the smallest signed distance of the enabled collision pairs (the same
// geometry and SRDF filtering as the collision process), frame poses and the CoM.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/data.hpp"
#include "hqp/geometry/distance.hpp"
#include "hqp/geometry/model.hpp"

namespace hqp::runcheck {

// A RobotState as it travels (joint order of the sender; base pose x y z qx qy qz qw).
struct StateSample {
  std::uint64_t seq = 0;
  double stamp = 0;  // s, system clock
  std::vector<std::string> names;
  std::vector<double> position;
  bool has_free_flyer = false;
  std::array<double, 7> base{0, 0, 0, 0, 0, 0, 1};
};

struct StateMetrics {
  double limit_violation = 0;  // max over joints of max(q_min - q, q - q_max, 0) [rad or m]
  std::string worst_joint;     // where it is largest (empty when 0)
  // Smallest signed distance over the enabled pairs closer than the margin; +inf if none is.
  double min_distance = std::numeric_limits<double>::infinity();
  std::string closest_pair;    // "bodyA|bodyB"
  // Every pair within the margin: (index into the collision model's pairs, signed distance).
  std::vector<std::pair<int, double>> close;
};

class StateChecker {
 public:
  // obstacles: JSON file of geometry::loadObstacles, or empty. margin: pairs farther apart
  // are not measured (min_distance is then +inf).
  StateChecker(const std::string& urdf, const std::string& srdf, const std::string& obstacles, bool free_flyer,
               double margin = 0.05);

  const geometry::Model& model() const { return model_; }
  // q in the model's order; throws std::invalid_argument if the sample does not fit the model.
  Eigen::VectorXd configuration(const StateSample& s) const;
  // Forward kinematics at q, then the metrics; frame/com queries below use this q.
  StateMetrics check(const Eigen::VectorXd& q);
  // Forward kinematics only (for framePose / com), cheaper than check().
  void kinematics(const Eigen::VectorXd& q);
  Eigen::Isometry3d framePose(const std::string& frame) const;
  Eigen::Vector3d com();
  std::string pairName(int pair) const;

 private:
  geometry::Model model_;
  geometry::Data data_;
  geometry::CollisionModel collision_;
  geometry::CollisionData cdata_;
  double margin_;
};

// Rotation angle of R_a^T R_b [rad].
double rotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace hqp::runcheck
