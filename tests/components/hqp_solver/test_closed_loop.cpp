// The TALOS stack of components/config/talos_stack.json in closed loop without DDS: solve,
// integrate the velocity with the geometry library, repeat. The hand reaches its target while
// joint limits are never exceeded and the feet and CoM stay regulated.
#include <gtest/gtest.h>

#include "hqp_controller/controller.hpp"
#include "talos_fixture.hpp"

namespace {

TEST(ClosedLoop, TalosReachesTheHandTargetWithFeetComAndLimitsHeld) {
  hqp::controller::Controller c(hqp::controller::loadStackConfig(HQP_TALOS_STACK_FILE));
  const auto srdf = hqp::geometry::loadSrdf(hqp::test::talosSrdf());
  Eigen::VectorXd q = hqp::geometry::groupStateConfiguration(c.model(), srdf, "half_sitting");
  const double dt = c.config().control_period;
  const hqp::controller::ExternalInput no_blocks{{nullptr}, {}};  // self-collision block left out

  double first_hand = -1, worst_feet = 0, worst_com = 0, worst_limit = 0;
  int iterations = 0;
  const int steps = 1500;
  for (int step = 0; step < steps; ++step) {
    c.setConfiguration(q);
    c.assemble(no_blocks);
    const hqp::Result& r = c.solve();
    ASSERT_EQ(r.status, hqp::Status::Optimal) << "step " << step << ": " << r.message;
    iterations += r.iterations;
    const double hand = c.task("right_hand")->error().norm();
    if (first_hand < 0) first_hand = hand;
    worst_feet = std::max({worst_feet, c.task("left_foot")->error().norm(), c.task("right_foot")->error().norm()});
    worst_com = std::max(worst_com, c.task("com")->error().norm());
    hqp::geometry::integrate(c.model(), q, r.u, dt, q);
    for (const auto& j : c.model().joints) {
      if (j.type == hqp::geometry::JointType::kFreeFlyer) continue;
      worst_limit = std::max({worst_limit, q[j.idx_q] - j.q_max, j.q_min - q[j.idx_q]});
    }
  }
  c.setConfiguration(q);
  c.assemble(no_blocks);
  const double final_hand = c.task("right_hand")->error().norm();
  std::printf("hand error %.4f -> %.2e m in %d steps; worst feet error %.2e, CoM %.2e; "
              "worst limit excess %.2e; %.2f iterations per step\n",
              first_hand, final_hand, steps, worst_feet, worst_com, worst_limit, double(iterations) / steps);
  EXPECT_GT(first_hand, 0.1);
  EXPECT_LT(final_hand, 2e-3);
  EXPECT_LE(worst_limit, 1e-9);  // k <= 1: q + v dt stays inside [q_min, q_max]
  EXPECT_LT(worst_feet, 1e-4);   // second-order integration error only
  EXPECT_LT(worst_com, 1e-3);
}

}  // namespace

// The unreachable target of tests/integration (beyond the arm with feet and CoM held): at the
// least error the hand level is rank deficient; without the velocity rows in that level
// (talos_stack.json "right_hand_damping") the exact solution put joints on opposite velocity
// bounds at every step (measured: a joint above 2 rad/s flipping sign at 3000 of 3000 steps
// after 2 s, the base turning at up to 5.7 rad/s, the hand still). The robot must come to rest.
TEST(ClosedLoop, TalosUnreachableTargetComesToRestWithoutChattering) {
  hqp::controller::Controller c(hqp::controller::loadStackConfig(HQP_TALOS_STACK_FILE));
  const auto srdf = hqp::geometry::loadSrdf(hqp::test::talosSrdf());
  Eigen::VectorXd q = hqp::geometry::groupStateConfiguration(c.model(), srdf, "half_sitting");
  const double dt = c.config().control_period;
  const hqp::controller::ExternalInput no_blocks{{nullptr}, {}};
  hqp::controller::TargetUpdate t;
  t.kind = hqp::controller::TargetUpdate::kPosition;
  t.position = Eigen::Vector3d(1.5, -0.4, 1.0);
  c.setTarget("right_hand", t);
  Eigen::VectorXd prev = Eigen::VectorXd::Zero(c.nv());
  double joint_max = 0, base_max = 0, hand = 0, first_hand = -1;
  int flips = 0;
  for (int step = 0; step < 4000; ++step) {
    c.setConfiguration(q);
    c.assemble(no_blocks);
    const hqp::Result& r = c.solve();
    ASSERT_EQ(r.status, hqp::Status::Optimal) << "step " << step << ": " << r.message;
    hand = c.task("right_hand")->error().norm();
    if (first_hand < 0) first_hand = hand;
    if (step >= 2000) {
      joint_max = std::max(joint_max, r.u.tail(c.nv() - 6).cwiseAbs().maxCoeff());
      base_max = std::max(base_max, r.u.head(6).norm());
      for (int j = 6; j < c.nv(); ++j) flips += std::abs(r.u[j]) > 0.1 && std::abs(prev[j]) > 0.1 && r.u[j] * prev[j] < 0;
    }
    prev = r.u;
    hqp::geometry::integrate(c.model(), q, r.u, dt, q);
  }
  std::printf("unreachable: hand error %.4f -> %.4f m; after 2 s: max joint speed %.2e rad/s, base twist %.2e, "
              "%d sign flips above 0.1 rad/s\n", first_hand, hand, joint_max, base_max, flips);
  EXPECT_LT(hand, first_hand - 0.5) << "the hand moved towards the target";
  EXPECT_LT(joint_max, 0.1);
  EXPECT_LT(base_max, 0.1);
  EXPECT_EQ(flips, 0);
}
