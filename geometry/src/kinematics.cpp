// Forward kinematics, Jacobians and centre of mass (no allocation in any of them).
#include "hqp/geometry/kinematics.hpp"

namespace hqp::geometry {
namespace {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

}  // namespace

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int n = static_cast<int>(model.joints.size());
  for (int i = 0; i < n; ++i) {
    const Joint& j = model.joints[i];
    Eigen::Isometry3d& X_WJ = data.X_WJ[i];
    if (j.parent >= 0) {
      X_WJ = data.X_WJ[j.parent] * j.X_PJ;
    } else {
      X_WJ = j.X_PJ;
    }
    switch (j.type) {
      case JointType::kFreeFlyer: {
        const Eigen::Quaterniond quat(q[j.idx_q + 6], q[j.idx_q + 3], q[j.idx_q + 4], q[j.idx_q + 5]);
        Eigen::Isometry3d X_JB = Eigen::Isometry3d::Identity();
        X_JB.linear() = quat.toRotationMatrix();
        X_JB.translation() = q.segment<3>(j.idx_q);
        X_WJ = X_WJ * X_JB;
        break;
      }
      case JointType::kRevolute:
        X_WJ.linear() = X_WJ.linear() * Eigen::AngleAxisd(q[j.idx_q], j.axis_J).toRotationMatrix();
        break;
      case JointType::kPrismatic:
        X_WJ.translation() += X_WJ.linear() * (j.axis_J * q[j.idx_q]);
        break;
    }
    data.axis_W[i] = X_WJ.linear() * j.axis_J;
  }
  const int nf = static_cast<int>(model.frames.size());
  for (int f = 0; f < nf; ++f) {
    const Frame& frame = model.frames[f];
    data.X_WF[f] = frame.joint >= 0 ? data.X_WJ[frame.joint] * frame.X_JF : frame.X_JF;
  }
}

void addPointJacobianAlong(const Model& model, const Data& data, int joint, const Eigen::Vector3d& p_WP,
                           const Eigen::Vector3d& n_W, double sign,
                           Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row) {
  if (joint < 0) return;
  for (int k : model.joints[joint].support) {
    const Joint& jk = model.joints[k];
    const Eigen::Isometry3d& X_WK = data.X_WJ[k];
    // n . (a x r) = a . (r x n), and n^T (-skew(r) R) = (r x n)^T R.
    switch (jk.type) {
      case JointType::kFreeFlyer: {
        const Eigen::Matrix3d& R_WB = X_WK.linear();
        const Eigen::Vector3d rxn = (p_WP - X_WK.translation()).cross(n_W);
        row.segment<3>(jk.idx_v) += sign * (R_WB.transpose() * n_W).transpose();
        row.segment<3>(jk.idx_v + 3) += sign * (R_WB.transpose() * rxn).transpose();
        break;
      }
      case JointType::kRevolute:
        row[jk.idx_v] += sign * data.axis_W[k].dot((p_WP - X_WK.translation()).cross(n_W));
        break;
      case JointType::kPrismatic:
        row[jk.idx_v] += sign * data.axis_W[k].dot(n_W);
        break;
    }
  }
}

void frameJacobian(const Model& model, const Data& data, int frame_id, ReferenceFrame reference,
                   Eigen::Ref<Matrix6X> J) {
  J.setZero();
  const Frame& frame = model.frames[frame_id];
  if (frame.joint < 0) return;
  const Eigen::Isometry3d& X_WF = data.X_WF[frame_id];
  const Eigen::Vector3d& p_WF = X_WF.translation();
  const bool local = reference == ReferenceFrame::kLocal;
  const Eigen::Matrix3d R_FW = X_WF.linear().transpose();
  for (int k : model.joints[frame.joint].support) {
    const Joint& jk = model.joints[k];
    const Eigen::Isometry3d& X_WK = data.X_WJ[k];
    switch (jk.type) {
      case JointType::kFreeFlyer: {
        const Eigen::Matrix3d& R_WB = X_WK.linear();
        const Eigen::Matrix3d Jw_lin = -skew(p_WF - X_WK.translation()) * R_WB;
        if (local) {
          J.block<3, 3>(0, jk.idx_v) = R_FW * R_WB;
          J.block<3, 3>(0, jk.idx_v + 3) = R_FW * Jw_lin;
          J.block<3, 3>(3, jk.idx_v + 3) = R_FW * R_WB;
        } else {
          J.block<3, 3>(0, jk.idx_v) = R_WB;
          J.block<3, 3>(0, jk.idx_v + 3) = Jw_lin;
          J.block<3, 3>(3, jk.idx_v + 3) = R_WB;
        }
        break;
      }
      case JointType::kRevolute: {
        const Eigen::Vector3d& a_W = data.axis_W[k];
        const Eigen::Vector3d lin = a_W.cross(p_WF - X_WK.translation());
        if (local) {
          J.col(jk.idx_v).head<3>() = R_FW * lin;
          J.col(jk.idx_v).tail<3>() = R_FW * a_W;
        } else {
          J.col(jk.idx_v).head<3>() = lin;
          J.col(jk.idx_v).tail<3>() = a_W;
        }
        break;
      }
      case JointType::kPrismatic:
        J.col(jk.idx_v).head<3>() = local ? Eigen::Vector3d(R_FW * data.axis_W[k]) : data.axis_W[k];
        break;
    }
  }
}

const Eigen::Vector3d& centerOfMass(const Model& model, Data& data) {
  Eigen::Vector3d moment = model.world_body.mass * model.world_body.p_JC;
  const int n = static_cast<int>(model.joints.size());
  for (int i = 0; i < n; ++i) moment += model.bodies[i].mass * (data.X_WJ[i] * model.bodies[i].p_JC);
  data.p_WCom = model.total_mass > 0.0 ? Eigen::Vector3d(moment / model.total_mass)
                                       : Eigen::Vector3d::Zero();
  return data.p_WCom;
}

const Eigen::Matrix3Xd& centerOfMassJacobian(const Model& model, Data& data) {
  const int n = static_cast<int>(model.joints.size());
  for (int i = 0; i < n; ++i) {
    data.subtree_mass[i] = model.bodies[i].mass;
    data.subtree_moment_W[i] = model.bodies[i].mass * (data.X_WJ[i] * model.bodies[i].p_JC);
  }
  Eigen::Vector3d moment = model.world_body.mass * model.world_body.p_JC;
  for (int i = n - 1; i >= 0; --i) {
    const int parent = model.joints[i].parent;
    if (parent >= 0) {
      data.subtree_mass[parent] += data.subtree_mass[i];
      data.subtree_moment_W[parent] += data.subtree_moment_W[i];
    } else {
      moment += data.subtree_moment_W[i];
    }
  }
  const double inv_mass = model.total_mass > 0.0 ? 1.0 / model.total_mass : 0.0;
  data.p_WCom = moment * inv_mass;
  for (int i = 0; i < n; ++i) {
    const Joint& j = model.joints[i];
    const Eigen::Vector3d& o_W = data.X_WJ[i].translation();
    const double m = data.subtree_mass[i];
    // Relative first moment of the subtree about the joint origin, in W.
    const Eigen::Vector3d s_W = data.subtree_moment_W[i] - m * o_W;
    switch (j.type) {
      case JointType::kFreeFlyer: {
        const Eigen::Matrix3d& R_WB = data.X_WJ[i].linear();
        data.J_WCom.middleCols<3>(j.idx_v) = (m * inv_mass) * R_WB;
        data.J_WCom.middleCols<3>(j.idx_v + 3) = -inv_mass * skew(s_W) * R_WB;
        break;
      }
      case JointType::kRevolute:
        data.J_WCom.col(j.idx_v) = inv_mass * data.axis_W[i].cross(s_W);
        break;
      case JointType::kPrismatic:
        data.J_WCom.col(j.idx_v) = (m * inv_mass) * data.axis_W[i];
        break;
    }
  }
  return data.J_WCom;
}

}  // namespace hqp::geometry
