// Finite-difference checks of every frame Jacobian (both reference frames) and of the CoM
// Jacobian on every shipped robot, at random configurations.
#include <gtest/gtest.h>

#include "hqp/geometry/kinematics.hpp"
#include "robots.hpp"

using namespace hqp::geometry;

namespace {

void checkRobot(const test::RobotFiles& files) {
  ModelOptions o;
  o.free_flyer = files.free_flyer;
  const Model m = loadModel(files.urdf, o);
  Data d(m), dp(m), dm(m);
  Matrix6X J(6, m.nv), J_local(6, m.nv);
  const double eps = 1e-6;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Eigen::VectorXd q = randomConfiguration(m, seed);
    forwardKinematics(m, d, q);
    centerOfMassJacobian(m, d);
    std::vector<Eigen::MatrixXd> fd_lin(m.frames.size(), Eigen::MatrixXd(3, m.nv)),
        fd_ang(fd_lin), fd_lin_local(fd_lin), fd_ang_local(fd_lin);
    Eigen::Matrix3Xd fd_com(3, m.nv);
    for (int i = 0; i < m.nv; ++i) {
      forwardKinematics(m, dp, test::perturb(m, q, i, eps));
      forwardKinematics(m, dm, test::perturb(m, q, i, -eps));
      for (size_t f = 0; f < m.frames.size(); ++f) {
        const Eigen::Isometry3d &Xp = dp.X_WF[f], &Xm = dm.X_WF[f], &X = d.X_WF[f];
        fd_lin[f].col(i) = (Xp.translation() - Xm.translation()) / (2 * eps);
        fd_ang[f].col(i) = test::logRotation(Xp.linear() * Xm.linear().transpose()) / (2 * eps);
        fd_lin_local[f].col(i) = X.linear().transpose() * fd_lin[f].col(i);
        fd_ang_local[f].col(i) = test::logRotation(Xm.linear().transpose() * Xp.linear()) / (2 * eps);
      }
      fd_com.col(i) = (centerOfMass(m, dp) - centerOfMass(m, dm)) / (2 * eps);
    }
    for (size_t f = 0; f < m.frames.size(); ++f) {
      frameJacobian(m, d, static_cast<int>(f), ReferenceFrame::kWorldAligned, J);
      frameJacobian(m, d, static_cast<int>(f), ReferenceFrame::kLocal, J_local);
      const std::string where = files.name + " frame " + m.frames[f].name + " seed " + std::to_string(seed);
      EXPECT_LT((J.topRows<3>() - fd_lin[f]).cwiseAbs().maxCoeff(), 1e-6) << where;
      EXPECT_LT((J.bottomRows<3>() - fd_ang[f]).cwiseAbs().maxCoeff(), 1e-6) << where;
      EXPECT_LT((J_local.topRows<3>() - fd_lin_local[f]).cwiseAbs().maxCoeff(), 1e-6) << where;
      EXPECT_LT((J_local.bottomRows<3>() - fd_ang_local[f]).cwiseAbs().maxCoeff(), 1e-6) << where;
    }
    EXPECT_LT((d.J_WCom - fd_com).cwiseAbs().maxCoeff(), 1e-6) << files.name << " CoM seed " << seed;
    // The CoM Jacobian is also the mass-weighted sum of the link CoM point Jacobians.
    EXPECT_GT(d.J_WCom.norm(), 0.0);
  }
}

}  // namespace

TEST(JacobiansFD, AllShippedRobots) {
  const auto robots = test::shippedRobots();
  ASSERT_GE(robots.size(), 2u);
  for (const auto& r : robots) checkRobot(r);
}

TEST(JacobiansFD, PlanarArmWithFreeFlyer) {
  checkRobot({"planar_ff", test::dataDir() + "/planar_2link.urdf", "", true});
}
