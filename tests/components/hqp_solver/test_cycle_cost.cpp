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

TEST(CycleCost, ABlockArrivingAtItsMaxRowsDoesNotResizeTheSolver) {
  // The controller sizes its solver for every external block at its max_rows when it is
  // built (Controller::reserveSolver): the cycle where the collision block first arrives,
  // at its largest, allocates only the level's and the result's own buffers (their row
  // counts change): 8 measured, 68 without the sizing (the solver's workspace growing;
  // 1.5-4 ms in the 1 kHz loop, docs/deployment.md).
  hqp::controller::Controller c(hqp::controller::loadStackConfig(HQP_TALOS_STACK_FILE));
  const auto srdf = hqp::geometry::loadSrdf(hqp::test::talosSrdf());
  const Eigen::VectorXd q = hqp::geometry::groupStateConfiguration(c.model(), srdf, "half_sitting");
  ASSERT_EQ(c.externals().size(), 1u);
  const int max_rows = c.externals()[0].max_rows;
  ASSERT_GT(max_rows, 100);
  ExternalBlock block;
  block.id = "self_collision";
  block.rows = max_rows;
  block.cols = c.nv();
  for (int r = 0; r < max_rows; ++r) {
    for (int col = 0; col < c.nv(); ++col)
      block.J.push_back(col == 6 + r % 32 ? -1.0 : (col == 6 + (7 * r + 3) % 32 ? 0.1 * (1 + r / 32) : 0.0));
    block.lb.push_back(-0.5 - 0.01 * r);
    block.ub.push_back(hqp::kInf);
    block.row_names.push_back("pair_" + std::to_string(r));
  }
  const hqp::controller::ExternalInput without{{nullptr}, {}};
  const hqp::controller::ExternalInput with{{&block}, {}};
  for (int step = 0; step < 5; ++step) {
    c.setConfiguration(q);
    c.assemble(without);
    ASSERT_EQ(c.solve().status, hqp::Status::Optimal);
  }
  const long before = hqp::bench::allocationCount();
  c.setConfiguration(q);
  c.assemble(with);
  const hqp::Result& r = c.solve();
  const long allocations = hqp::bench::allocationCount() - before;
  ASSERT_EQ(r.status, hqp::Status::Optimal) << r.message;
  EXPECT_EQ(c.problem().levels[static_cast<size_t>(c.externals()[0].level)].rows(), max_rows)
      << "the block's level holds the block alone in talos_stack.json";
  std::printf("cycle where a %d-row block arrives: %ld heap allocations\n", max_rows, allocations);
  EXPECT_LE(allocations, 8);
}

}  // namespace
