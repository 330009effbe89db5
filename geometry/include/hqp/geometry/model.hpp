#pragma once
// Robot kinematic model built once from a URDF (Pinocchio-style Model/Data split: the Model is
// never modified by algorithms; every buffer lives in Data, see data.hpp).
//
// Notation (Drake monogram): X_AB is the pose of frame B in frame A, p_AB the position of B's
// origin from A's origin expressed in A, R_AB the rotation. W is the world, J a joint frame,
// F an operational frame (a URDF link), B the free-flyer base. Units: metres, radians, kg.

#include <Eigen/Geometry>
#include <string>
#include <unordered_map>
#include <vector>

namespace hqp::geometry {

/// Joint types handled by the model. A URDF `continuous` joint is a kRevolute joint with
/// infinite position limits (one configuration coordinate, not cos/sin). URDF `fixed` joints
/// are merged: their child links become frames of the parent joint's body.
enum class JointType { kFreeFlyer, kRevolute, kPrismatic };

/// One movable joint. Joints are stored in topological order: parent < child index.
struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  int parent = -1;                  ///< parent joint index, -1 for the world (universe)
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame at q = 0 in parent joint frame
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       ///< unit axis in J (revolute, prismatic)
  int idx_q = 0, idx_v = 0;         ///< first coordinate in q and in v
  int nq = 1, nv = 1;               ///< 7/6 for the free-flyer, 1/1 otherwise
  double q_min = -1e300, q_max = 1e300;  ///< position limits (rad or m); infinite if none
  double v_max = 1e300;             ///< velocity limit (rad/s or m/s); infinite if none
  bool continuous = false;          ///< URDF `continuous` (no position limits)
  bool mimic = false;               ///< URDF `mimic`: kept as an independent coordinate
  std::vector<int> support;         ///< joints from the root to this one, inclusive, increasing
};

enum class FrameKind { kLink, kFixedJoint };

/// An operational frame rigidly attached to a joint's body: every URDF link (kLink), and every
/// URDF fixed joint (kFixedJoint).
struct Frame {
  std::string name;
  FrameKind kind = FrameKind::kLink;
  int joint = -1;                   ///< supporting joint, -1 for the world
  Eigen::Isometry3d X_JF = Eigen::Isometry3d::Identity();  ///< frame in its joint frame
};

/// Body inertia lumped on a joint (all links rigidly attached to it). Only mass and CoM are used.
struct BodyMass {
  double mass = 0.0;                ///< kg
  Eigen::Vector3d p_JC = Eigen::Vector3d::Zero();  ///< CoM in the joint frame, metres
};

/// The robot model. Build it with loadModel(); treat it as const afterwards.
struct Model {
  std::string name;                 ///< URDF robot name
  std::string urdf_path;            ///< file it was loaded from
  std::vector<Joint> joints;        ///< topological order
  std::vector<Frame> frames;
  std::vector<BodyMass> bodies;     ///< one per joint
  BodyMass world_body;              ///< links fixed to the world (no free-flyer)
  double total_mass = 0.0;
  int nq = 0, nv = 0;
  bool free_flyer = false;          ///< joint 0 is the free-flyer `root_joint`
  std::unordered_map<std::string, int> joint_index, frame_index;

  /// Index of a joint by name; throws std::out_of_range naming the joint when unknown.
  int jointId(const std::string& joint_name) const;
  /// Index of a frame (link or fixed joint) by name; throws std::out_of_range when unknown.
  int frameId(const std::string& frame_name) const;
  /// Neutral configuration: zeros, identity base quaternion, and joints with limits that exclude
  /// zero clamped into their range.
  Eigen::VectorXd neutralConfiguration() const;
};

/// Options of loadModel().
struct ModelOptions {
  bool free_flyer = false;          ///< add a 6-dof `root_joint` between world and root link
  std::string free_flyer_name = "root_joint";
};

/// Loads a URDF. Throws std::runtime_error with the file name on a missing or malformed file.
Model loadModel(const std::string& urdf_path, const ModelOptions& options = {});

/// Free-flyer configuration convention: q = [p_WB (3), quaternion of R_WB as x y z w (4)],
/// v = [linear velocity of B's origin expressed in B (3), angular velocity of B in B (3)]
/// (the "local" convention of Pinocchio). Revolute/prismatic: one q and one v each.
///
/// Integrates v for dt seconds from q: q_out = q (+) v dt. For the free-flyer this is the SE(3)
/// exponential map, X_WB(q_out) = X_WB(q) exp(dt [v]); other joints add v dt. q_out may alias q.
void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out);

/// Uniformly random configuration within position limits (continuous and unbounded: [-pi, pi];
/// free-flyer: position in [-1, 1]^3, uniformly random unit quaternion). seed selects the draw.
Eigen::VectorXd randomConfiguration(const Model& model, unsigned seed);

}  // namespace hqp::geometry
