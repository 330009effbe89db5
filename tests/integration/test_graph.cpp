// Integration tests of the TALOS control graph: robot_state (1 kHz simulation), collision and
// hqp_solver as real processes on the loopback profile, the test as recorder and target/block
// publisher. Every wait is for samples or events with a timeout; no sleep synchronises.
// Domains 100-105 (one per test), namespace with the test's pid.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <thread>

#include "graph_fixture.hpp"
#include "hqp_dds/stamp.hpp"

namespace {

using namespace hqp::itest;
using hqp::msg::JointVelocityCommand;
using hqp::msg::SolverDiagnostics;

double toleranceMs() {
  const char* t = std::getenv("HQP_TEST_TIMING_TOLERANCE_MS");
  return t != nullptr ? std::atof(t) : 60.0;
}

// Waits (bounded) until `text` is in the log; a process log is the event source here.
bool waitLog(const std::string& path, const std::string& text, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (hqp::test::count_lines_with(path, text) > 0) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

std::vector<hqp::msg::RobotState> statesAfter(const std::vector<hqp::msg::RobotState>& all, size_t from) {
  return {all.begin() + static_cast<long>(std::min(from, all.size())), all.end()};
}

// feet_tol: the feet drift allowed. 1 mm for ordinary reaches; an unreachable target drives the
// joints at their velocity limits for ~0.5 s, and the one-cycle delay between a state and the
// application of its command (more when a loaded 2-core machine stalls a process) then lets the
// feet slip a few mm before their gain (10/s) brings them back.
void expectHigherLevelsHold(const RunFigures& f, const std::string& logs, double feet_tol = 1e-3) {
  EXPECT_LE(f.max_limit_violation, 1e-9) << "joint " << f.worst_joint << "; " << logs;
  EXPECT_GE(f.min_distance, kDs - 1e-4) << "pair " << f.closest_pair << "; " << logs;
  EXPECT_LE(f.preexisting_decrease, 1e-6) << "pairs below d_s from the start: " << f.preexisting;
  EXPECT_LE(f.feet_drift, feet_tol) << logs;
  EXPECT_LE(f.feet_rot_drift, 2 * feet_tol) << logs;
  EXPECT_LE(f.com_drift, 5e-3) << logs;
}

const Eigen::Vector3d kStackTarget(0.30, -0.35, 0.95);  // talos_stack.json right_hand
const Eigen::Vector3d kReach(0.35, -0.45, 1.05);
const Eigen::Vector3d kFar(1.50, -0.40, 1.00);           // beyond the arm with feet and CoM fixed
// Reaching it takes the fingertips into the table (obstacles_talos.json): with the collision
// level above the hand they stop at d_s, short of it.
const Eigen::Vector3d kInTable(0.48, -0.30, 0.80);

// ---------------------------------------------------------------------------------------------
TEST(TalosGraph, ReachesHandTargetWithinLimitsAndClearance) {
  Graph g(100, "reach");
  g.startAll();
  ASSERT_TRUE(g.waitRunning());
  ASSERT_TRUE(g.waitHandNear(kStackTarget, 5e-3, 20s)) << "stack target not reached; " << g.logs();
  g.setHandTarget(kReach);
  ASSERT_TRUE(g.waitHandNear(kReach, 2e-3, 20s)) << "target not reached; " << g.logs();
  ASSERT_TRUE(g.waitStates(200, 5s));
  const auto states = g.states.samples();
  const RunFigures f = analyse(states, kReach);
  ASSERT_GT(f.states, 1000u);
  EXPECT_LT(f.hand_error.back(), 2e-3);
  expectHigherLevelsHold(f, g.logs());
  // Once tracking, the solver never failed. A hold (a collision block older than its 20 ms
  // deadline: the documented safe behaviour) may happen when the 2-core machine stalls a
  // process; it must stay rare.
  const auto diags = g.diagnostics.samples();
  size_t first_ok = 0, holds = 0;
  while (first_ok < diags.size() && diags[first_ok].status_text().find("hold") != std::string::npos) ++first_ok;
  for (size_t i = first_ok; i < diags.size(); ++i) {
    ASSERT_EQ(diags[i].status(), 0) << diags[i].status_text();
    holds += diags[i].status_text().find("hold") != std::string::npos;
  }
  EXPECT_LE(holds, diags.size() / 100) << "holds: " << holds << " of " << diags.size() << "; " << g.logs();
  std::printf("reach: %zu states, final hand error %.2e m, max limit violation %.1e, min distance %.4f m (%s), "
              "feet drift %.1e m, CoM drift %.1e m, %zu hold cycle(s) of %zu\n",
              f.states, f.hand_error.back(), f.max_limit_violation, f.min_distance, f.closest_pair.c_str(),
              f.feet_drift, f.com_drift, holds, diags.size());
}

// ---------------------------------------------------------------------------------------------
// The hand error after the target is set, and where the run ended.
struct Unreachable {
  RunFigures f;
  std::vector<SolverDiagnostics> diags;
};

Unreachable runUnreachable(Graph& g, const std::string& stack, const Eigen::Vector3d& target,
                           std::vector<std::string> solver_args = {}) {
  g.startAll(stack, std::move(solver_args));
  EXPECT_TRUE(g.waitRunning());
  const size_t from = g.states.size();
  g.setHandTarget(target);
  EXPECT_TRUE(g.waitStates(6000, 30s)) << g.logs();  // 6 s of robot time
  return {analyse(statesAfter(g.states.samples(), from), target), g.diagnostics.samples()};
}

TEST(TalosGraph, UnreachableTargetConvergesToLeastError) {
  Graph g(101, "unreachable");
  const Unreachable r = runUnreachable(g, kConfig + "/talos_stack.json", kFar);
  const RunFigures& f = r.f;
  ASSERT_GT(f.states, 3000u);
  // After a 2 s transient the error does not grow (by more than 0.5 mm from one state to the
  // next: the knee-to-knee damper and the joint limits switching in and out of the active set
  // under the one-cycle command delay), stays away from 0, and has settled over the last second.
  const double t0 = f.stamp.front();
  double worst_increase = 0;
  size_t i0 = 0;
  while (i0 < f.states && f.stamp[i0] - t0 < 2.0) ++i0;
  for (size_t i = i0 + 1; i < f.states; ++i) worst_increase = std::max(worst_increase, f.hand_error[i] - f.hand_error[i - 1]);
  double last_second_min = 1e300, last_second_max = 0;
  for (size_t i = 0; i < f.states; ++i)
    if (f.stamp.back() - f.stamp[i] < 1.0) {
      last_second_min = std::min(last_second_min, f.hand_error[i]);
      last_second_max = std::max(last_second_max, f.hand_error[i]);
    }
  for (size_t i = 0; i < f.states; i += 1000)
    std::printf("  t %.2f s  hand error %.5f m\n", f.stamp[i] - t0, f.hand_error[i]);
  EXPECT_LE(worst_increase, 5e-4) << g.logs();
  EXPECT_GT(f.hand_error.back(), 0.01) << "the target is out of reach";
  EXPECT_LT(f.hand_error.back(), f.hand_error.front() - 0.05) << "the hand moved towards it";
  EXPECT_LT(last_second_max - last_second_min, 1e-3) << "converged";
  expectHigherLevelsHold(f, g.logs(), 1e-2);
  std::printf("unreachable: error %.4f -> %.4f m, worst increase after 2 s %.1e m, last-second spread %.1e m, "
              "min distance %.4f m (%s), min table distance %.4g m (%s; 1e+300: none within 0.05 m), feet drift %.1e, CoM drift %.1e\n",
              f.hand_error.front(), f.hand_error.back(), worst_increase, last_second_max - last_second_min,
              f.min_distance, f.closest_pair.c_str(), f.min_table_distance, f.closest_table_pair.c_str(), f.feet_drift,
              f.com_drift);
}

// ---------------------------------------------------------------------------------------------
// Known limitation (measured, see the report in docs/deployment.md): with the hand pushed into the
// table, the dampers above it hold the gripper near d_s but not exactly (1-6 mm inside d_s, in
// latest and in synchronous mode alike); this test checks the change of hierarchy, the reach
// tests check d >= d_s for ordinary targets.
TEST(TalosGraph, LevelsMovedByConfigurationChangeTheHierarchy) {
  const std::string reordered = HQP_INTEGRATION_DIR "/talos_stack_reordered.json";
  Unreachable base, moved;
  {
    Graph g(102, "hierarchy_a");
    base = runUnreachable(g, kConfig + "/talos_stack.json", kInTable);
  }
  {
    Graph g(102, "hierarchy_b");
    moved = runUnreachable(g, reordered, kInTable);
  }
  ASSERT_FALSE(base.diags.empty());
  ASSERT_FALSE(moved.diags.empty());
  const SolverDiagnostics& a = base.diags.back();
  const SolverDiagnostics& b = moved.diags.back();
  const std::vector<std::string> a_names = {"joint_limits", "feet", "com", "self_collision", "right_hand", "posture"};
  const std::vector<std::string> b_names = {"feet", "com", "right_hand", "joint_limits", "self_collision", "posture"};
  EXPECT_EQ(a.level_names(), a_names);
  EXPECT_EQ(b.level_names(), b_names);
  const uint32_t joints = 32;  // talos_reduced: 32 actuated joints, one bound row each
  ASSERT_EQ(a.level_rows().size(), 6u);
  ASSERT_EQ(b.level_rows().size(), 6u);
  EXPECT_EQ(a.level_rows()[0], joints);
  EXPECT_EQ(b.level_rows()[3], joints);
  const uint32_t hand_rows = 3 + 38;  // position + the level's velocity (damping) rows over nv = 38
  EXPECT_EQ(a.level_rows()[4], hand_rows);
  EXPECT_EQ(b.level_rows()[2], hand_rows);
  EXPECT_GT(b.level_rows()[4], 0u) << "the hand in the table: collision rows active at level 4";
  // Behaviour: with the dampers above the hand, the hand stops before the table (d >= d_s);
  // below it, the hand task wins and the gripper goes through the clearance.
  EXPECT_GE(base.f.min_distance, kDs - 0.01) << base.f.closest_pair;
  EXPECT_LT(moved.f.min_distance, -0.02) << "the gripper goes into the table: " << moved.f.closest_pair;
  EXPECT_GT(base.f.min_distance, moved.f.min_distance + 0.02);
  EXPECT_LT(moved.f.hand_error.back(), base.f.hand_error.back() - 0.01);
  EXPECT_GT(base.f.hand_error.back(), 0.01) << "the table stops the hand";
  // The slack of the level below the hand: zero where the inequalities are above it.
  EXPECT_GT(b.level_slack_norms()[4] + b.level_slack_norms()[3], 1e-6) << "lower inequality levels give way";
  std::printf("hierarchy: default stack: hand error %.4f m, min distance %.4f m (%s), limit violation %.1e; "
              "reordered: hand error %.4f m, min distance %.4f m (%s), limit violation %.1e\n",
              base.f.hand_error.back(), base.f.min_distance, base.f.closest_pair.c_str(), base.f.max_limit_violation,
              moved.f.hand_error.back(), moved.f.min_distance, moved.f.closest_pair.c_str(),
              moved.f.max_limit_violation);
}

// ---------------------------------------------------------------------------------------------
// Arrival time of the first command with mode `mode` after index `from`.
std::optional<Clock::time_point> firstCommand(Graph& g, size_t from, int mode, std::chrono::milliseconds timeout) {
  size_t at = 0;
  const bool ok = g.commands.wait(
      [&](const std::vector<JointVelocityCommand>& v) {
        for (size_t i = from; i < v.size(); ++i)
          if (v[i].mode() == mode) {
            at = i;
            return true;
          }
        return false;
      },
      timeout);
  if (!ok) return std::nullopt;
  return g.commands.arrivals()[at];
}

TEST(TalosGraph, CollisionKilledHoldsAndRestartResumes) {
  Graph g(103, "fault_collision");
  g.startAll();
  ASSERT_TRUE(g.waitRunning());
  ASSERT_TRUE(g.waitHandNear(kStackTarget, 5e-3, 20s)) << g.logs();
  g.setHandTarget(kReach);
  // Mid-motion: the hand has covered a third of the way.
  const double d0 = (kReach - kStackTarget).norm();
  ASSERT_TRUE(g.waitHandNear(kReach, 0.66 * d0, 10s)) << g.logs();
  const size_t from = g.commands.size();
  const auto kill_time = Clock::now();
  g.collision->signal(SIGKILL);
  ASSERT_TRUE(g.collision->wait(5s).has_value());
  const auto hold = firstCommand(g, from, hqp::msg::kHold, 5s);
  ASSERT_TRUE(hold.has_value()) << "no hold command after the kill; " << g.logs();
  const double detect_ms = std::chrono::duration<double, std::milli>(*hold - kill_time).count();
  // Block deadline 20 ms (age check) or liveliness 50 ms, whichever comes first.
  EXPECT_LT(detect_ms, 20.0 + toleranceMs()) << g.logs();
  // The robot comes to rest: 200 states after the hold, every velocity is zero, q constant.
  const size_t s_from = g.states.size();
  ASSERT_TRUE(g.waitStates(300, 5s));
  const auto st = g.states.samples();
  const auto& rest = st.back();
  for (size_t i = s_from + 100; i < st.size(); ++i) {
    for (double v : st[i].velocity()) ASSERT_EQ(v, 0.0) << "state " << st[i].seq();
    ASSERT_EQ(st[i].position(), rest.position());
  }
  const auto diags = g.diagnostics.samples();
  EXPECT_NE(diags.back().status_text().find("hold: self_collision"), std::string::npos) << diags.back().status_text();
  EXPECT_TRUE(g.solver->wait(0ms) == std::nullopt) << "the solver keeps running";

  // Restart: tracking again, and the target is reached.
  const size_t c_from = g.commands.size();
  g.collision.reset();
  g.startCollision();
  ASSERT_TRUE(firstCommand(g, c_from, hqp::msg::kTrack, 20s).has_value()) << "no tracking after restart; " << g.logs();
  ASSERT_TRUE(g.waitHandNear(kReach, 2e-3, 20s)) << g.logs();
  EXPECT_GE(hqp::test::count_lines_with(g.log("hqp_solver"), "command: hold ("), 1);
  EXPECT_GE(hqp::test::count_lines_with(g.log("hqp_solver"), "command: tracking again"), 1);
  const RunFigures f = analyse(g.states.samples(), kReach);
  expectHigherLevelsHold(f, g.logs());
  std::printf("fault collision: hold command %.1f ms after kill -9; resumed and reached the target (error %.1e m)\n",
              detect_ms, f.hand_error.back());
}

TEST(TalosGraph, RobotStateKilledSolverWaitsAndRestartResumes) {
  Graph g(104, "fault_robot_state");
  g.startAll();
  ASSERT_TRUE(g.waitRunning());
  g.setHandTarget(kReach);
  ASSERT_TRUE(g.waitHandNear(kReach, 0.1, 20s)) << g.logs();
  g.robot_state->signal(SIGKILL);
  ASSERT_TRUE(g.robot_state->wait(5s).has_value());
  const auto killed = Clock::now();
  // state_deadline_ms 100: the solver says so, and keeps running.
  ASSERT_TRUE(waitLog(g.log("hqp_solver"), "no robot state for", 5s)) << g.logs();
  const double said_ms = std::chrono::duration<double, std::milli>(Clock::now() - killed).count();
  EXPECT_LT(said_ms, 100.0 + 50.0 + toleranceMs());
  EXPECT_TRUE(g.solver->wait(0ms) == std::nullopt);
  EXPECT_TRUE(g.collision->wait(0ms) == std::nullopt);
  // No state, no command (robot_state's own timeout brings a robot to rest).
  const size_t c0 = g.commands.size();
  EXPECT_FALSE(g.commands.wait([&](const auto& v) { return v.size() > c0 + 2; }, 300ms));

  const size_t c_from = g.commands.size();
  g.robot_state.reset();
  g.startRobotState();
  ASSERT_TRUE(firstCommand(g, c_from, hqp::msg::kTrack, 20s).has_value()) << g.logs();
  ASSERT_TRUE(g.waitHandNear(kReach, 2e-3, 20s)) << g.logs();
  EXPECT_GE(hqp::test::count_lines_with(g.log("hqp_solver"), "robot state received"), 2) << g.logs();
  std::printf("fault robot_state: solver said 'no robot state' %.0f ms after kill -9; resumed after restart\n", said_ms);
}

// ---------------------------------------------------------------------------------------------
hqp::msg::ConstraintBlock probeBlock(std::uint64_t seq, int n) {
  hqp::msg::ConstraintBlock b;
  b.id("probe");
  b.header().stamp(hqp::dds::now_stamp());
  b.state_seq(seq);
  b.level(-1);
  b.rows(2);
  b.cols(static_cast<uint32_t>(n));
  b.J().assign(static_cast<size_t>(2 * n), 0.0);
  b.J()[6 + 10] = 1.0;
  b.J()[static_cast<size_t>(n) + 6 + 11] = 1.0;
  b.lb({-10.0, -10.0});
  b.ub({10.0, 10.0});
  b.row_names({"a", "b"});
  return b;
}

TEST(TalosGraph, BadBlocksAreRejectedWithoutDisturbingOtherLevels) {
  Graph g(105, "bad_input");
  g.startAll(HQP_INTEGRATION_DIR "/talos_stack_probe.json");
  ASSERT_TRUE(g.waitRunning());
  ASSERT_TRUE(g.block_writer->wait_for_matched(1, 10s));
  g.setHandTarget(kReach);
  const size_t c_start = g.commands.size();
  const int n = 38;  // 6 + 32
  struct Case { const char* reason; std::function<void(hqp::msg::ConstraintBlock&)> corrupt; };
  const std::vector<Case> cases = {
      {"probe: non-finite J", [](auto& b) { b.J()[7] = std::nan(""); }},
      {"probe: wrong column count", [&](auto& b) { b.cols(static_cast<uint32_t>(n - 1)); b.J().resize(static_cast<size_t>(2 * (n - 1))); }},
      {"probe: lb > ub", [](auto& b) { b.lb()[1] = 20.0; }},
  };
  auto latestSeq = [&] { return g.states.samples().back().seq(); };
  for (const Case& c : cases) {
    const size_t d0 = g.diagnostics.size();
    hqp::msg::ConstraintBlock b = probeBlock(latestSeq(), n);
    c.corrupt(b);
    ASSERT_TRUE(g.block_writer->write(b));
    std::optional<SolverDiagnostics> seen;
    // Best effort: resend once if the sample was lost.
    for (int attempt = 0; attempt < 3 && !seen; ++attempt) {
      if (attempt > 0) g.block_writer->write(b);
      g.diagnostics.wait(
          [&](const std::vector<SolverDiagnostics>& v) {
            for (size_t i = d0; i < v.size(); ++i)
              for (const auto& r : v[i].rejected_blocks())
                if (r.rfind(c.reason, 0) == 0) {
                  seen = v[i];
                  return true;
                }
            return false;
          },
          2s);
    }
    ASSERT_TRUE(seen.has_value()) << c.reason << " not reported; " << g.logs();
    const SolverDiagnostics& d = *seen;
    EXPECT_EQ(d.status(), 0) << d.status_text();
    EXPECT_EQ(d.status_text().find("hold"), std::string::npos) << d.status_text();
    ASSERT_EQ(d.level_names()[3], "probe");
    EXPECT_EQ(d.level_rows()[0], 32u) << "joint limits";
    EXPECT_EQ(d.level_rows()[1], 12u) << "feet";
    EXPECT_EQ(d.level_rows()[2], 3u) << "com";
    EXPECT_EQ(d.level_rows()[3], 0u) << "the rejected block is left out";
    EXPECT_EQ(d.level_rows()[5], 3u + 38u) << "right hand: position + velocity (damping) rows";
  }
  // A good block is used (2 rows at its level, nothing rejected).
  {
    const size_t d0 = g.diagnostics.size();
    ASSERT_TRUE(g.block_writer->write(probeBlock(latestSeq(), n)));
    ASSERT_TRUE(g.diagnostics.wait(
        [&](const std::vector<SolverDiagnostics>& v) {
          for (size_t i = d0; i < v.size(); ++i)
            if (v[i].level_rows()[3] == 2 && v[i].rejected_blocks().empty()) return true;
          return false;
        },
        3s))
        << g.logs();
  }
  // Commands never held, and the hand still reaches its target.
  const auto cmds = g.commands.samples();
  for (size_t i = c_start; i < cmds.size(); ++i) ASSERT_EQ(cmds[i].mode(), hqp::msg::kTrack) << "command " << i;
  ASSERT_TRUE(g.waitHandNear(kReach, 2e-3, 20s)) << g.logs();
  const std::string log = g.log("hqp_solver");
  EXPECT_EQ(hqp::test::count_lines_with(log, "block 'probe' rejected: non-finite J"), 1) << hqp::test::read_text(log);
  EXPECT_EQ(hqp::test::count_lines_with(log, "block 'probe' rejected: wrong column count"), 1);
  EXPECT_EQ(hqp::test::count_lines_with(log, "block 'probe' rejected: lb > ub"), 1);
  expectHigherLevelsHold(analyse(g.states.samples(), kReach), g.logs());
}

}  // namespace
