// The cost of one control cycle of the core on the TALOS stack of talos_stack.json (the
// hqp_solver node's cycle without DDS): kinematics + task rows + external block copy
// (assemble) and the warm-started solve. Once the levels are sized, a cycle with unchanged
// row counts must not touch the heap, and the figures are printed (median / p99 in us) so
// that a regression in the assembly shows up next to the solver's own time.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "alloc_counter.hpp"
#include "hqp_controller/controller.hpp"
#include "talos_fixture.hpp"

namespace {

using hqp::controller::ExternalBlock;

// A self-collision-like block: `rows` dampers over the wire columns, named rows.
ExternalBlock dampers(int n, int rows) {
  ExternalBlock b;
  b.id = "self_collision";
  b.rows = rows;
  b.cols = n;
  for (int r = 0; r < rows; ++r) {
    for (int col = 0; col < n; ++col) b.J.push_back(col == 8 + r ? -1.0 : (col == 20 + r ? 0.3 : 0.0));
    b.lb.push_back(-0.5);
    b.ub.push_back(hqp::kInf);
    b.row_names.push_back("arm_right_" + std::to_string(r) + "_link|torso_2_link_" + std::to_string(r));
  }
  return b;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

TEST(CycleCost, TalosCycleDoesNotAllocateOnceSized) {
  hqp::controller::Controller c(hqp::controller::loadStackConfig(HQP_TALOS_STACK_FILE));
  const auto srdf = hqp::geometry::loadSrdf(hqp::test::talosSrdf());
  Eigen::VectorXd q = hqp::geometry::groupStateConfiguration(c.model(), srdf, "half_sitting");
  const double dt = c.config().control_period;
  ASSERT_EQ(c.externals().size(), 1u);
  const ExternalBlock block = dampers(c.nv(), 6);
  hqp::controller::ExternalInput input{{&block}, {}};
  Eigen::VectorXd next = q;

  using Clock = std::chrono::steady_clock;
  const int warmup = 50, steps = 1000;
  std::vector<double> assemble_us, solve_us;
  assemble_us.reserve(steps);
  solve_us.reserve(steps);
  long allocations = 0;
  for (int step = 0; step < warmup + steps; ++step) {
    const long before = hqp::bench::allocationCount();
    const auto t0 = Clock::now();
    c.setConfiguration(q);
    c.assemble(input);
    const auto t1 = Clock::now();
    const hqp::Result& r = c.solve();
    const auto t2 = Clock::now();
    if (step >= warmup) {
      allocations += hqp::bench::allocationCount() - before;
      assemble_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      solve_us.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
    }
    ASSERT_EQ(r.status, hqp::Status::Optimal) << "step " << step << ": " << r.message;
    hqp::geometry::integrate(c.model(), q, r.u, dt, next);
    q.swap(next);
  }
  std::printf("TALOS cycle over %d steps [us]: assemble median %.1f p99 %.1f, solve median %.1f p99 %.1f; "
              "%ld heap allocations\n",
              steps, quantile(assemble_us, 0.5), quantile(assemble_us, 0.99), quantile(solve_us, 0.5),
              quantile(solve_us, 0.99), allocations);
  EXPECT_EQ(allocations, 0);
}

}  // namespace
