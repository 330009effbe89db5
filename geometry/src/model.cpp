// URDF -> Model (joint tree, limits, masses, frames).
#include "hqp/geometry/model.hpp"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "urdf_util.hpp"

namespace hqp::geometry {
namespace {

/// A number as a message shows it ("-2", not std::to_string's "-2.000000").
std::string text(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

void addMass(BodyMass& body, double mass, const Eigen::Vector3d& p_JC) {
  if (mass <= 0.0) return;
  const double total = body.mass + mass;
  body.p_JC = (body.mass * body.p_JC + mass * p_JC) / total;
  body.mass = total;
}

class Builder {
 public:
  Builder(Model& model, const urdf::ModelInterface& urdf) : model_(model), urdf_(urdf) {}

  void addFreeFlyer(const std::string& name) {
    Joint j;
    j.name = name;
    j.type = JointType::kFreeFlyer;
    j.nq = 7;
    j.nv = 6;
    pushJoint(std::move(j));
  }

  void visit(const urdf::Link& link, int joint, const Eigen::Isometry3d& X_JL) {
    addFrame(link.name, FrameKind::kLink, joint, X_JL);
    if (link.inertial) {
      // A negative mass was skipped without a word (the CoM then ignored the link).
      if (!(link.inertial->mass >= 0.0))
        throw std::runtime_error("URDF link '" + link.name + "': mass " + text(link.inertial->mass) +
                                 " is negative");
      const Eigen::Vector3d p_JC = X_JL * toIsometry(link.inertial->origin).translation();
      addMass(joint < 0 ? model_.world_body : model_.bodies[joint], link.inertial->mass, p_JC);
    }
    for (const auto& uj : link.child_joints) {
      const Eigen::Isometry3d X_JC = X_JL * toIsometry(uj->parent_to_joint_origin_transform);
      auto child = urdf_.getLink(uj->child_link_name);
      if (!child) throw std::runtime_error("URDF joint '" + uj->name + "': unknown child link");
      if (uj->type == urdf::Joint::FIXED) {
        addFrame(uj->name, FrameKind::kFixedJoint, joint, X_JC);
        visit(*child, joint, X_JC);
        continue;
      }
      visit(*child, addJoint(*uj, joint, X_JC), Eigen::Isometry3d::Identity());
    }
  }

 private:
  int addJoint(const urdf::Joint& uj, int parent, const Eigen::Isometry3d& X_PJ) {
    Joint j;
    j.name = uj.name;
    j.parent = parent;
    j.X_PJ = X_PJ;
    j.mimic = static_cast<bool>(uj.mimic);
    switch (uj.type) {
      case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointType::kRevolute; j.continuous = true; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
      default:
        throw std::runtime_error("URDF joint '" + uj.name +
                                 "': unsupported type (floating/planar); use ModelOptions::free_flyer");
    }
    const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
    if (axis.norm() < 1e-12) throw std::runtime_error("URDF joint '" + uj.name + "': zero axis");
    j.axis_J = axis.normalized();
    if (uj.limits) {
      if (!j.continuous) {
        j.q_min = uj.limits->lower;
        j.q_max = uj.limits->upper;
        if (j.q_min > j.q_max)
          throw std::runtime_error("URDF joint '" + uj.name + "': lower limit above upper limit");
      }
      // 0 is read as "no velocity limit" (a placeholder in some URDFs); a negative one was
      // too, without a word.
      if (!(uj.limits->velocity >= 0.0))
        throw std::runtime_error("URDF joint '" + uj.name + "': velocity limit " + text(uj.limits->velocity) +
                                 " is negative (0 means none)");
      if (uj.limits->velocity > 0.0) j.v_max = uj.limits->velocity;
    }
    return pushJoint(std::move(j));
  }

  int pushJoint(Joint j) {
    const int id = static_cast<int>(model_.joints.size());
    j.idx_q = model_.nq;
    j.idx_v = model_.nv;
    model_.nq += j.nq;
    model_.nv += j.nv;
    if (j.parent >= 0) j.support = model_.joints[j.parent].support;
    j.support.push_back(id);
    model_.joint_index.emplace(j.name, id);
    model_.joints.push_back(std::move(j));
    model_.bodies.emplace_back();
    return id;
  }

  void addFrame(const std::string& name, FrameKind kind, int joint, const Eigen::Isometry3d& X_JF) {
    Frame f;
    f.name = name;
    f.kind = kind;
    f.joint = joint;
    f.X_JF = X_JF;
    model_.frame_index.emplace(name, static_cast<int>(model_.frames.size()));
    model_.frames.push_back(std::move(f));
  }

  Model& model_;
  const urdf::ModelInterface& urdf_;
};

}  // namespace

int Model::jointId(const std::string& joint_name) const {
  auto it = joint_index.find(joint_name);
  if (it == joint_index.end())
    throw std::out_of_range("unknown joint '" + joint_name + "' in model '" + name + "'");
  return it->second;
}

int Model::frameId(const std::string& frame_name) const {
  auto it = frame_index.find(frame_name);
  if (it == frame_index.end())
    throw std::out_of_range("unknown frame '" + frame_name + "' in model '" + name + "'");
  return it->second;
}

Eigen::VectorXd Model::neutralConfiguration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
  for (const Joint& j : joints) {
    if (j.type == JointType::kFreeFlyer) {
      q[j.idx_q + 6] = 1.0;
    } else {
      q[j.idx_q] = std::min(std::max(0.0, j.q_min), j.q_max);
    }
  }
  return q;
}

Model loadModel(const std::string& urdf_path, const ModelOptions& options) {
  urdf::ModelInterfaceSharedPtr urdf = parseUrdfOrThrow(urdf_path);
  Model model;
  model.name = urdf->getName();
  model.urdf_path = urdf_path;
  Builder builder(model, *urdf);
  int root_joint = -1;
  if (options.free_flyer) {
    builder.addFreeFlyer(options.free_flyer_name);
    root_joint = 0;
    model.free_flyer = true;
  }
  builder.visit(*urdf->getRoot(), root_joint, Eigen::Isometry3d::Identity());
  model.total_mass = model.world_body.mass;
  for (const BodyMass& b : model.bodies) model.total_mass += b.mass;
  return model;
}

namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}
}  // namespace

void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out) {
  for (const Joint& j : model.joints) {
    if (j.type != JointType::kFreeFlyer) {
      q_out[j.idx_q] = q[j.idx_q] + dt * v[j.idx_v];
      continue;
    }
    const Eigen::Vector3d p_WB = q.segment<3>(j.idx_q);
    const Eigen::Quaterniond quat_WB(q[j.idx_q + 6], q[j.idx_q + 3], q[j.idx_q + 4], q[j.idx_q + 5]);
    const Eigen::Vector3d v_B = dt * v.segment<3>(j.idx_v);    // displacement, in B
    const Eigen::Vector3d phi_B = dt * v.segment<3>(j.idx_v + 3);  // rotation vector, in B
    const double theta = phi_B.norm();
    // SE(3) exponential: translation V(phi) v with V = I + b [phi] + c [phi]^2.
    double b, c;
    if (theta < 1e-6) {
      b = 0.5 - theta * theta / 24.0;
      c = 1.0 / 6.0 - theta * theta / 120.0;
    } else {
      b = (1.0 - std::cos(theta)) / (theta * theta);
      c = (theta - std::sin(theta)) / (theta * theta * theta);
    }
    const Eigen::Matrix3d S = skew(phi_B);
    const Eigen::Vector3d dp_B = v_B + b * (S * v_B) + c * (S * (S * v_B));
    const Eigen::Quaterniond dquat =
        theta < 1e-12 ? Eigen::Quaterniond::Identity()
                      : Eigen::Quaterniond(Eigen::AngleAxisd(theta, phi_B / theta));
    const Eigen::Quaterniond quat_new = (quat_WB * dquat).normalized();
    q_out.segment<3>(j.idx_q) = p_WB + quat_WB * dp_B;
    q_out[j.idx_q + 3] = quat_new.x();
    q_out[j.idx_q + 4] = quat_new.y();
    q_out[j.idx_q + 5] = quat_new.z();
    q_out[j.idx_q + 6] = quat_new.w();
  }
}

Eigen::VectorXd randomConfiguration(const Model& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd q(model.nq);
  for (const Joint& j : model.joints) {
    if (j.type == JointType::kFreeFlyer) {
      for (int i = 0; i < 3; ++i) q[j.idx_q + i] = 2.0 * unit(rng) - 1.0;
      Eigen::Vector4d quat;
      for (int i = 0; i < 4; ++i) quat[i] = normal(rng);
      q.segment<4>(j.idx_q + 3) = quat.normalized();
      continue;
    }
    const bool bounded = std::isfinite(j.q_min) && std::isfinite(j.q_max) &&
                         j.q_max - j.q_min < 1e6;
    const double lo = bounded ? j.q_min : -M_PI, hi = bounded ? j.q_max : M_PI;
    q[j.idx_q] = lo + (hi - lo) * unit(rng);
  }
  return q;
}

}  // namespace hqp::geometry
