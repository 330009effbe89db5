// Repeated FK, frame Jacobians and CoM Jacobian calls do not allocate (operator new counted).
#include <gtest/gtest.h>

#include <cstdlib>

#include "hqp/geometry/distance.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "hqp/geometry/srdf.hpp"
#include "robots.hpp"
#include "operator_new_counter.hpp"

using namespace hqp::geometry;

TEST(NoAllocation, KinematicsLoop) {
  const std::string dir = test::robotsDir() + "/talos/";
  const Model m = loadModel(dir + "talos_reduced.urdf", {true});
  Data d(m);
  Matrix6X J(6, m.nv);
  const Eigen::VectorXd q = randomConfiguration(m, 5);
  const int frames[] = {m.frameId("leg_left_6_link"), m.frameId("arm_right_7_link")};
  const long before = hqp::test::operatorNewCount();
  for (int it = 0; it < 100; ++it) {
    forwardKinematics(m, d, q);
    for (int f : frames) {
      frameJacobian(m, d, f, ReferenceFrame::kWorldAligned, J);
      frameJacobian(m, d, f, ReferenceFrame::kLocal, J);
    }
    centerOfMassJacobian(m, d);
  }
  EXPECT_EQ(hqp::test::operatorNewCount() - before, 0);
  std::vector<int> probe(3);  // the counter works
  EXPECT_GT(hqp::test::operatorNewCount() - before, 0);
}

// The self-collision pass calls no operator new: TALOS at half_sitting (no pair penetrates; see
// SelfCollisionPassWithPenetration below). (Counts operator new only. Through fcl::distance,
// Convex::findExtremeVertex allocated a vector at every support call.)
TEST(NoAllocation, SelfCollisionPassWithoutPenetration) {
  const std::string dir = test::robotsDir() + "/talos/";
  const Model m = loadModel(dir + "talos_reduced.urdf", {true});
  CollisionModel c = loadCollisionModel(m, dir + "talos_reduced.urdf");
  const Srdf srdf = loadSrdf(dir + "talos.srdf");
  removeDisabledPairs(m, c, srdf);
  Data d(m);
  CollisionData cd(m, c);
  forwardKinematics(m, d, groupStateConfiguration(m, srdf, "half_sitting"));
  DistanceOptions opt;
  opt.margin = 0.05;
  const int n = computeDistances(m, d, c, cd, opt);
  ASSERT_GT(n, 0);
  for (int k = 0; k < n; ++k) ASSERT_GT(cd.distances[k].distance, 0.0);
  const long before = hqp::test::operatorNewCount();
  for (int it = 0; it < 20; ++it) computeDistances(m, d, c, cd, opt);
  EXPECT_EQ(hqp::test::operatorNewCount() - before, 0);
  // The damper rows from the distances, supporting-plane rows included (preallocated buffers).
  DamperParams p;
  PlaneDamperOptions po;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(n) * po.max_rows_per_pair, m.nv);
  Eigen::VectorXd lb(A.rows());
  std::vector<PlaneRowInfo> info(static_cast<size_t>(A.rows()));
  const long before_rows = hqp::test::operatorNewCount();
  int rows = 0;
  for (int it = 0; it < 20; ++it) {
    rows = fillPlaneDamperRows(m, d, c, cd, p, po, A, lb, info.data());
    fillDamperRows(cd, p, A, lb);
  }
  EXPECT_EQ(hqp::test::operatorNewCount() - before_rows, 0);
  EXPECT_GT(rows, 0);
}

// Penetrating pairs too: the EPA is ours (fixed-size polytope, geometry/src/epa_penetration.hpp),
// libccd's (which malloc'ed its polytope, and can abort) is not called. TALOS at random postures,
// many of them with legs through each other.
TEST(NoAllocation, SelfCollisionPassWithPenetration) {
  const std::string dir = test::robotsDir() + "/talos/";
  const Model m = loadModel(dir + "talos_reduced.urdf", {true});
  CollisionModel c = loadCollisionModel(m, dir + "talos_reduced.urdf");
  removeDisabledPairs(m, c, loadSrdf(dir + "talos.srdf"));
  Data d(m);
  CollisionData cd(m, c);
  std::vector<Eigen::VectorXd> postures;
  for (unsigned seed = 1; seed <= 30; ++seed) postures.push_back(randomConfiguration(m, 1000 + seed));
  DistanceOptions opt;
  opt.margin = 0.05;
  for (const auto& q : postures) {  // warm-up: support seeds, nothing else to size
    forwardKinematics(m, d, q);
    computeDistances(m, d, c, cd, opt);
  }
  int penetrating = 0;
  const long before = hqp::test::operatorNewCount();
  for (const auto& q : postures) {
    forwardKinematics(m, d, q);
    const int n = computeDistances(m, d, c, cd, opt);
    for (int k = 0; k < n; ++k) penetrating += cd.distances[k].distance < 0.0;
  }
  EXPECT_EQ(hqp::test::operatorNewCount() - before, 0);
  EXPECT_GT(penetrating, 10);
}
