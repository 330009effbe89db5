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
