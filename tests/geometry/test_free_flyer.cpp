// Free-flyer: configuration convention, integration against the closed-form screw motion.
#include <gtest/gtest.h>

#include <cmath>

#include "hqp/geometry/kinematics.hpp"
#include "robots.hpp"

using namespace hqp::geometry;

namespace {
Model flyingArm() {
  ModelOptions o;
  o.free_flyer = true;
  return loadModel(test::dataDir() + "/planar_2link.urdf", o);
}
}  // namespace

TEST(FreeFlyer, ConfigurationLayout) {
  const Model m = flyingArm();
  EXPECT_EQ(m.nq, 10);
  EXPECT_EQ(m.nv, 9);
  EXPECT_EQ(m.joints[0].name, "root_joint");
  EXPECT_EQ(m.joints[0].type, JointType::kFreeFlyer);
  Eigen::VectorXd q = m.neutralConfiguration();
  q.head<3>() << 0.1, -0.2, 0.3;
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  q.segment<4>(3) << quat.x(), quat.y(), quat.z(), quat.w();
  Data d(m);
  forwardKinematics(m, d, q);
  const Eigen::Isometry3d& X_WB = d.X_WF[m.frameId("base")];
  EXPECT_LT((X_WB.translation() - Eigen::Vector3d(0.1, -0.2, 0.3)).norm(), 1e-14);
  EXPECT_LT((X_WB.linear() - quat.toRotationMatrix()).norm(), 1e-14);
}

TEST(FreeFlyer, IntegrationMatchesScrewMotion) {
  const Model m = flyingArm();
  Eigen::VectorXd q = m.neutralConfiguration();
  const Eigen::Quaterniond quat0(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -1, 0.2).normalized()));
  const Eigen::Vector3d p0(0.5, 1.0, -0.25);
  q.head<3>() = p0;
  q.segment<4>(3) << quat0.x(), quat0.y(), quat0.z(), quat0.w();
  q[7] = 0.2;
  // Body twist: forward speed 0.8 m/s along x_B, yaw rate 2 rad/s about z_B, climb 0.1 m/s along z_B.
  const double vx = 0.8, vz = 0.1, wz = 2.0;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv);
  v << vx, 0, vz, 0, 0, wz, 1.5, 0, 0;
  for (double t : {0.001, 0.3, 1.0, 2.5}) {
    Eigen::VectorXd q_t(m.nq);
    integrate(m, q, v, t, q_t);
    // Closed form: a helix in the initial body frame.
    const Eigen::Vector3d p_B(vx / wz * std::sin(wz * t), vx / wz * (1 - std::cos(wz * t)), vz * t);
    const Eigen::Vector3d p_expected = p0 + quat0 * p_B;
    const Eigen::Quaterniond quat_expected = quat0 * Eigen::Quaterniond(Eigen::AngleAxisd(wz * t, Eigen::Vector3d::UnitZ()));
    EXPECT_LT((q_t.head<3>() - p_expected).norm(), 1e-12) << "t = " << t;
    const Eigen::Quaterniond quat_t(q_t[6], q_t[3], q_t[4], q_t[5]);
    EXPECT_NEAR(quat_t.norm(), 1.0, 1e-14);
    EXPECT_NEAR(std::abs(quat_t.dot(quat_expected)), 1.0, 1e-12);
    EXPECT_NEAR(q_t[7], 0.2 + 1.5 * t, 1e-14);
    EXPECT_DOUBLE_EQ(q_t[8], 0.0);
  }
  // Pure translation in the body frame.
  v.setZero();
  v.head<3>() << 1, 2, 3;
  Eigen::VectorXd q_t(m.nq);
  integrate(m, q, v, 0.5, q_t);
  EXPECT_LT((q_t.head<3>() - (p0 + quat0 * Eigen::Vector3d(0.5, 1.0, 1.5))).norm(), 1e-14);
}

TEST(FreeFlyer, BaseJacobianIsBodyTwist) {
  const Model m = flyingArm();
  const Eigen::VectorXd q = randomConfiguration(m, 3);
  Data d(m);
  forwardKinematics(m, d, q);
  Matrix6X J(6, m.nv);
  frameJacobian(m, d, m.frameId("base"), ReferenceFrame::kLocal, J);
  EXPECT_LT((J.leftCols<6>() - Eigen::Matrix<double, 6, 6>::Identity()).norm(), 1e-12);
  EXPECT_LT(J.rightCols(3).norm(), 1e-15);
}
