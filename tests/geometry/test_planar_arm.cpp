// Hand-derived 2-link planar arm (plus a prismatic slider): FK, Jacobians, CoM, joint limits.
#include <gtest/gtest.h>

#include <cmath>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/joint_limits.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "robots.hpp"

using namespace hqp::geometry;

namespace {
Model arm() { return loadModel(test::dataDir() + "/planar_2link.urdf"); }
}  // namespace

TEST(PlanarArm, Structure) {
  const Model m = arm();
  EXPECT_EQ(m.nq, 3);
  EXPECT_EQ(m.nv, 3);
  ASSERT_EQ(m.joints.size(), 3u);
  EXPECT_EQ(m.joints[m.jointId("joint1")].idx_v, 0);
  EXPECT_EQ(m.joints[m.jointId("joint2")].idx_v, 1);
  EXPECT_TRUE(m.joints[m.jointId("joint2")].continuous);
  EXPECT_EQ(m.joints[m.jointId("slider")].type, JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(m.joints[0].q_min, -1.5);
  EXPECT_DOUBLE_EQ(m.joints[0].v_max, 3.0);
  EXPECT_DOUBLE_EQ(m.total_mass, 4.0);
  EXPECT_EQ(m.frames[m.frameId("tip")].kind, FrameKind::kLink);
  EXPECT_EQ(m.frames[m.frameId("tip_joint")].kind, FrameKind::kFixedJoint);
}

TEST(PlanarArm, ForwardKinematicsAndJacobianMatchClosedForm) {
  const Model m = arm();
  Data d(m);
  const int tip = m.frameId("tip");
  Matrix6X J(6, m.nv), J_local(6, m.nv);
  for (double q1 : {-1.2, 0.0, 0.7, 1.9}) {
    for (double q2 : {-2.5, 0.3, 3.0}) {
      const double s = 0.25;
      Eigen::VectorXd q(3);
      q << q1, q2, s;
      forwardKinematics(m, d, q);
      const double c1 = std::cos(q1), s1 = std::sin(q1), c12 = std::cos(q1 + q2), s12 = std::sin(q1 + q2);
      const Eigen::Vector3d p_expected(c1 + 0.5 * c12, s1 + 0.5 * s12, 0.1);
      EXPECT_LT((d.X_WF[tip].translation() - p_expected).norm(), 1e-12);
      const Eigen::Matrix3d R_expected = Eigen::AngleAxisd(q1 + q2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      EXPECT_LT((d.X_WF[tip].linear() - R_expected).norm(), 1e-12);

      frameJacobian(m, d, tip, ReferenceFrame::kWorldAligned, J);
      Matrix6X J_expected = Matrix6X::Zero(6, 3);
      J_expected.col(0) << -s1 - 0.5 * s12, c1 + 0.5 * c12, 0, 0, 0, 1;
      J_expected.col(1) << -0.5 * s12, 0.5 * c12, 0, 0, 0, 1;
      EXPECT_LT((J - J_expected).norm(), 1e-12);

      frameJacobian(m, d, tip, ReferenceFrame::kLocal, J_local);
      // In the tip frame the tip moves along its y axis: column 0 is (0, |r|-ish...) -> check by rotation.
      Matrix6X J_rot(6, 3);
      J_rot.topRows<3>() = R_expected.transpose() * J_expected.topRows<3>();
      J_rot.bottomRows<3>() = R_expected.transpose() * J_expected.bottomRows<3>();
      EXPECT_LT((J_local - J_rot).norm(), 1e-12);
      EXPECT_NEAR(J_local(1, 1), 0.5, 1e-12);  // joint 2 moves the tip along its own y by 0.5 m/rad

      const Eigen::Vector3d com_expected =
          (2.0 * Eigen::Vector3d(0.5 * c1, 0.5 * s1, 0.1) +
           1.0 * Eigen::Vector3d(c1 + 0.25 * c12, s1 + 0.25 * s12, 0.1) + 1.0 * Eigen::Vector3d(s, 0, -0.5)) / 4.0;
      EXPECT_LT((centerOfMass(m, d) - com_expected).norm(), 1e-12);
      const Eigen::Matrix3Xd& Jc = centerOfMassJacobian(m, d);
      Eigen::Matrix3Xd Jc_expected(3, 3);
      Jc_expected.col(0) << (-1.0 * s1 - s1 - 0.25 * s12) / 4.0, (1.0 * c1 + c1 + 0.25 * c12) / 4.0, 0;
      Jc_expected.col(1) << -0.25 * s12 / 4.0, 0.25 * c12 / 4.0, 0;
      Jc_expected.col(2) << 0.25, 0, 0;
      EXPECT_LT((Jc - Jc_expected).norm(), 1e-12);
      EXPECT_LT((d.p_WCom - com_expected).norm(), 1e-12);
    }
  }
}

TEST(PlanarArm, CapsulePatternIsMerged) {
  const Model m = arm();
  const CollisionModel c = loadCollisionModel(m, test::dataDir() + "/planar_2link.urdf");
  ASSERT_EQ(c.bodies.size(), 2u);  // link1: cylinder + 2 spheres -> one capsule; link2: sphere
  EXPECT_EQ(c.bodies[0].shape.type, ShapeType::kCapsule);
  EXPECT_DOUBLE_EQ(c.bodies[0].shape.length, 0.8);
  EXPECT_EQ(c.bodies[1].shape.type, ShapeType::kSphere);
  CollisionOptions keep;
  keep.merge_capsules = false;
  EXPECT_EQ(loadCollisionModel(m, test::dataDir() + "/planar_2link.urdf", keep).bodies.size(), 4u);
}

TEST(PlanarArm, JointLimitBounds) {
  const Model m = arm();
  JointLimitParams p;
  p.dt = 0.01;
  p.k = 0.5;
  std::vector<BoundRow> rows;
  Eigen::VectorXd q(3);
  q << 1.99, 1.0, -0.2;
  jointLimitBounds(m, q, p, rows);
  ASSERT_EQ(rows.size(), 3u);
  // joint1: k (q_min - q)/dt = 0.5 (-3.49)/0.01 = -174.5 -> velocity limit -3; ub = 0.5 * 0.01 / 0.01 = 0.5.
  EXPECT_EQ(rows[0].col, 0);
  EXPECT_DOUBLE_EQ(rows[0].lb, -3.0);
  EXPECT_NEAR(rows[0].ub, 0.5, 1e-12);
  // joint2 is continuous: velocity limits only.
  EXPECT_DOUBLE_EQ(rows[1].lb, -4.0);
  EXPECT_DOUBLE_EQ(rows[1].ub, 4.0);
  // slider: lb = 0.5 (-0.3 + 0.2)/0.01 = -5 -> -0.5 (v limit); ub = min(0.5 * 0.6/0.01, 0.5).
  EXPECT_DOUBLE_EQ(rows[2].lb, -0.5);
  EXPECT_DOUBLE_EQ(rows[2].ub, 0.5);
  p.velocity_limits = false;
  jointLimitBounds(m, q, p, rows);
  EXPECT_NEAR(rows[2].lb, -5.0, 1e-12);
  EXPECT_NEAR(rows[2].ub, 30.0, 1e-12);
  // Outside the range: come back.
  q << 2.5, 0, 0;
  p.velocity_limits = true;
  jointLimitBounds(m, q, p, rows);
  EXPECT_LE(rows[0].ub, 0.0);
  EXPECT_LE(rows[0].lb, rows[0].ub);
  Eigen::MatrixXd A(3, 3);
  Eigen::VectorXd lb(3), ub(3);
  fillDenseBounds(rows, A, lb, ub);
  EXPECT_EQ(A, Eigen::MatrixXd::Identity(3, 3));
  EXPECT_DOUBLE_EQ(lb[1], -4.0);
  EXPECT_DOUBLE_EQ(ub[2], rows[2].ub);
}
