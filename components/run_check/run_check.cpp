#include "run_check.hpp"

#include <cmath>
#include <stdexcept>

#include "hqp/geometry/kinematics.hpp"
#include "hqp/geometry/srdf.hpp"

namespace hqp::runcheck {

namespace {
geometry::CollisionModel loadCollision(const geometry::Model& model, const std::string& urdf, const std::string& srdf,
                                       const std::string& obstacles) {
  geometry::CollisionModel c = geometry::loadCollisionModel(model, urdf);
  if (!srdf.empty()) geometry::removeDisabledPairs(model, c, geometry::loadSrdf(srdf));
  if (!obstacles.empty()) geometry::loadObstacles(c, obstacles);
  return c;
}
}  // namespace

StateChecker::StateChecker(const std::string& urdf, const std::string& srdf, const std::string& obstacles,
                           bool free_flyer, double margin)
    : model_(geometry::loadModel(urdf, {free_flyer})),
      data_(model_),
      collision_(loadCollision(model_, urdf, srdf, obstacles)),
      cdata_(model_, collision_),
      margin_(margin) {}

Eigen::VectorXd StateChecker::configuration(const StateSample& s) const {
  if (s.names.size() != s.position.size()) throw std::invalid_argument("name and position sizes differ");
  if (s.has_free_flyer != model_.free_flyer) throw std::invalid_argument("free flyer does not match the model");
  Eigen::VectorXd q = model_.neutralConfiguration();
  size_t found = 0;
  for (size_t i = 0; i < s.names.size(); ++i) {
    auto it = model_.joint_index.find(s.names[i]);
    if (it == model_.joint_index.end()) throw std::invalid_argument("unknown joint " + s.names[i]);
    q[model_.joints[static_cast<size_t>(it->second)].idx_q] = s.position[i];
    ++found;
  }
  if (found + (model_.free_flyer ? 1 : 0) != model_.joints.size())
    throw std::invalid_argument("the state does not list every joint");
  if (model_.free_flyer) {
    for (int k = 0; k < 7; ++k) q[k] = s.base[static_cast<size_t>(k)];
    q.segment<4>(3).normalize();
  }
  return q;
}

StateMetrics StateChecker::check(const Eigen::VectorXd& q) {
  StateMetrics m;
  for (const geometry::Joint& j : model_.joints) {
    if (j.type == geometry::JointType::kFreeFlyer) continue;
    const double x = q[j.idx_q];
    const double v = std::max({j.q_min - x, x - j.q_max, 0.0});
    if (v > m.limit_violation) {
      m.limit_violation = v;
      m.worst_joint = j.name;
    }
  }
  geometry::forwardKinematics(model_, data_, q);
  geometry::DistanceOptions opt;
  opt.margin = margin_;
  const int n = geometry::computeDistances(model_, data_, collision_, cdata_, opt);
  for (int i = 0; i < n; ++i) {
    const geometry::PairDistance& d = cdata_.distances[static_cast<size_t>(i)];
    m.close.emplace_back(d.pair, d.distance);
    if (d.distance < m.min_distance) {
      m.min_distance = d.distance;
      m.closest_pair = pairName(d.pair);
    }
  }
  return m;
}

void StateChecker::kinematics(const Eigen::VectorXd& q) { geometry::forwardKinematics(model_, data_, q); }

Eigen::Isometry3d StateChecker::framePose(const std::string& frame) const {
  return data_.X_WF[static_cast<size_t>(model_.frameId(frame))];
}

std::string StateChecker::pairName(int pair) const {
  const geometry::CollisionPair& p = collision_.pairs[static_cast<size_t>(pair)];
  return collision_.bodies[static_cast<size_t>(p.first)].name + "|" + collision_.bodies[static_cast<size_t>(p.second)].name;
}

Eigen::Vector3d StateChecker::com() { return geometry::centerOfMass(model_, data_); }

double rotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

}  // namespace hqp::runcheck
