#pragma once
// Forward kinematics, frame Jacobians and centre of mass. Call forwardKinematics() first; the
// other functions read the placements it stored in Data. None of them allocates.
//
// Jacobian layout: 6 x nv, rows 0-2 the linear velocity of the frame origin, rows 3-5 the
// angular velocity of the frame, both expressed in the frame selected by ReferenceFrame.

#include <Eigen/Core>

#include "hqp/geometry/data.hpp"
#include "hqp/geometry/model.hpp"

namespace hqp::geometry {

/// Frame in which a Jacobian's velocities are expressed.
enum class ReferenceFrame {
  kWorldAligned,  ///< velocity of F's origin, axes of W (Pinocchio's LOCAL_WORLD_ALIGNED)
  kLocal,         ///< velocity of F's origin, axes of F (Pinocchio's LOCAL)
};

using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Computes X_WJ for every joint and X_WF for every frame at configuration q (size nq).
/// Precondition: a free-flyer quaternion q[3..6] is unit norm (it is used as given).
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

/// 6 x nv Jacobian J_WF of frame frame_id (columns of joints not supporting it are zero).
/// Precondition: forwardKinematics() at the same q; J has 6 rows and nv columns.
void frameJacobian(const Model& model, const Data& data, int frame_id, ReferenceFrame reference,
                   Eigen::Ref<Matrix6X> J);

/// J_WP is the 3 x nv Jacobian, in W, of the linear velocity of a point p_WP (in W, metres)
/// rigidly attached to the body of joint `joint` (-1: the world, zero). Adds sign * n^T J_WP
/// (the point's velocity along the direction n, in W) into `row` (1 x nv) without forming J_WP:
/// one dot per joint of the chain. A distance Jacobian row n^T (J_1(p_1) - J_2(p_2)) is two calls.
void addPointJacobianAlong(const Model& model, const Data& data, int joint, const Eigen::Vector3d& p_WP,
                           const Eigen::Vector3d& n_W, double sign,
                           Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row);

/// Centre of mass p_WCom of the whole robot in W, stored in data.p_WCom and returned.
const Eigen::Vector3d& centerOfMass(const Model& model, Data& data);

/// Centre of mass and its 3 x nv Jacobian in W (data.p_WCom, data.J_WCom), in O(n).
const Eigen::Matrix3Xd& centerOfMassJacobian(const Model& model, Data& data);

}  // namespace hqp::geometry
