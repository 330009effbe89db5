// The qualitative claims of Escande, Mansard & Wieber (ICRA 2010, Sec. XII-B) on a shortened
// TALOS run of the paper scenario (components/paper, docs/paper-reproduction.md):
// - the joint limits are never violated;
// - CoM and feet stay at regulation while the hand target is out of reach;
// - the hand error decreases monotonically to its least value (not zero) while out of reach,
//   and converges to zero once the target is back within reach;
// - warm-started and cold solves give the same trajectory;
// and of the self-collision variant: with self-collision above reaching the arm stays at d_s or
// more (to 0.1 mm) from the rest of the body; moved below reaching, the hand gets closer to its target and
// the distance goes below d_s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "paper_runner.hpp"

namespace {

using hqp::paper::RunOptions;
using hqp::paper::RunOutput;
using hqp::paper::Scenario;
using hqp::paper::SolverMode;

std::string dataFile(const char* name) { return std::string(HQP_PAPER_TEST_DIR) + "/" + name; }

int taskIndex(const RunOutput& out, const std::string& name) {
  for (size_t i = 0; i < out.task_names.size(); ++i)
    if (out.task_names[i] == name) return static_cast<int>(i);
  return -1;
}

int switchStep(const Scenario& s) {
  int step = -1;
  for (const auto& t : s.targets)
    if (t.step > 0) step = step < 0 ? t.step : std::min(step, t.step);
  return step;
}

// One run of the short scenario per solver mode, shared by the tests.
class PaperScenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = std::make_unique<Scenario>(hqp::paper::loadScenario(dataFile("paper_short_scenario.json")));
    RunOptions o;
    o.mode = SolverMode::kWarm;
    o.compare_cold = true;
    warm_ = std::make_unique<RunOutput>(hqp::paper::runScenario(*scenario_, o));
    // Cold: no time warm start (the solver's cold solve, level-to-level warm
    // start on). The "from scratch" variant of Fig. 1 also settles the few
    // numerically rank-deficient least-error steps of the hand on u of its own
    // (docs/paper-reproduction.md).
    o.mode = SolverMode::kStage;
    o.compare_cold = false;
    cold_ = std::make_unique<RunOutput>(hqp::paper::runScenario(*scenario_, o));
  }
  static void TearDownTestSuite() {
    warm_.reset();
    cold_.reset();
    scenario_.reset();
  }
  static std::unique_ptr<Scenario> scenario_;
  static std::unique_ptr<RunOutput> warm_, cold_;
};
std::unique_ptr<Scenario> PaperScenario::scenario_;
std::unique_ptr<RunOutput> PaperScenario::warm_, PaperScenario::cold_;

TEST_F(PaperScenario, EverySolveIsOptimalAndJointLimitsAreNeverViolated) {
  double worst = -1e300;
  int active_limit_steps = 0;
  for (const auto& r : warm_->steps) {
    ASSERT_EQ(r.status, hqp::Status::Optimal) << "step " << r.step;
    worst = std::max(worst, r.max_limit_excess);
    active_limit_steps += r.active_inequalities > 0;
  }
  std::printf("worst joint-limit excess %.3e rad; %d of %zu steps with an active joint limit\n", worst,
              active_limit_steps, warm_->steps.size());
  EXPECT_LE(worst, 1e-12);  // k = 0.5 < 1: q + dt u stays inside [q_min, q_max] up to rounding
  // The out-of-reach phase must push the arm into its limits, else the scenario tests nothing.
  EXPECT_GT(active_limit_steps, 0);
}

TEST_F(PaperScenario, ComAndFeetStayRegulatedWhileTheHandIsOutOfReach) {
  const int sw = switchStep(*scenario_);
  ASSERT_GT(sw, 0);
  const int com = taskIndex(*warm_, "com"), lf = taskIndex(*warm_, "left_foot"), rf = taskIndex(*warm_, "right_foot");
  ASSERT_GE(com, 0);
  ASSERT_GE(lf, 0);
  ASSERT_GE(rf, 0);
  double worst_com = 0, worst_feet = 0, worst_all = 0;
  for (const auto& r : warm_->steps) {
    const double feet = std::max(r.task_error[static_cast<size_t>(lf)], r.task_error[static_cast<size_t>(rf)]);
    worst_all = std::max({worst_all, feet, r.task_error[static_cast<size_t>(com)]});
    if (r.step >= sw) continue;
    worst_com = std::max(worst_com, r.task_error[static_cast<size_t>(com)]);
    worst_feet = std::max(worst_feet, feet);
  }
  std::printf("out of reach: worst CoM error %.3e m, feet %.3e; whole run %.3e\n", worst_com, worst_feet, worst_all);
  // Regulation: the solver gives them zero slack at every step (the higher levels are never
  // sacrificed to the hand); what remains is the integration error of one period (second order
  // in dt u, largest while the whole body moves fast at the start), corrected at gain 100.
  EXPECT_LT(worst_com, 1e-4);
  EXPECT_LT(worst_feet, 5e-4);
  EXPECT_LT(worst_all, 5e-4);
  for (const auto& r : warm_->steps)
    for (size_t k = 0; k + 2 < r.slack.size() && k < 3; ++k)
      ASSERT_LT(r.slack[k], 1e-8) << "level " << warm_->level_names[k] << " step " << r.step;
}

TEST_F(PaperScenario, HandErrorDecreasesToItsLeastValueThenToZero) {
  const int sw = switchStep(*scenario_);
  const int hand = warm_->hand_index;
  ASSERT_GE(hand, 0);
  const auto& s = warm_->steps;
  auto e = [&](int i) { return s[static_cast<size_t>(i)].task_error[static_cast<size_t>(hand)]; };
  // Out of reach: non-increasing, except for a chattering of ~1e-6 m around the least value
  // (velocity bounds of weakly coupled joints, e.g. the head through the CoM, saturate in
  // alternate directions at the least-error point: docs/paper-reproduction.md).
  double least_seen = e(0), worst_increase = 0, worst_increase_far = 0;
  for (int i = 1; i < sw; ++i) least_seen = std::min(least_seen, e(i));
  for (int i = 1; i < sw; ++i) {
    const double d = e(i) - e(i - 1);
    worst_increase = std::max(worst_increase, d);
    if (e(i - 1) > least_seen + 1e-2) worst_increase_far = std::max(worst_increase_far, d);
  }
  // Back within reach: non-increasing all the way to zero.
  int increases = 0;
  for (int i = sw + 1; i < static_cast<int>(s.size()); ++i) increases += e(i) > e(i - 1) + 1e-12;
  const double least = e(sw - 1), before = e(sw - 1 - sw / 10);
  const auto lit = std::find(warm_->level_names.begin(), warm_->level_names.end(), "right_hand");
  ASSERT_NE(lit, warm_->level_names.end());
  const int hl = static_cast<int>(lit - warm_->level_names.begin());
  std::printf("hand error %.4f -> %.6f at step %d (least seen %.6f, slack %.3e); worst increase %.2e (%.2e farther "
              "than 1e-2 from the least); %.4f after the move -> %.3e at the end, %d increases\n",
              e(0), least, sw, least_seen, s[static_cast<size_t>(sw - 1)].slack[static_cast<size_t>(hl)],
              worst_increase, worst_increase_far, e(sw), warm_->final_hand_error, increases);
  EXPECT_LE(worst_increase_far, 1e-9);  // a strict descent until within 1 cm of its least value
  // (measured: the chattering starts ~5e-3 above it, where the first weak joints saturate)
  // Then within the chattering. Why 1e-5 m per step: a joint that flips between its velocity
  // bounds +-v from one step to the next moves the hand by dt * 2 v * c, c its coupling to the
  // hand through the hierarchy (m/rad). The chattering joints are the weakly coupled ones (head,
  // v = 1 rad/s: measured rise 8.9e-7 m, c ~ 4e-4 m/rad); 1e-5 m admits c up to 5e-3 m/rad and
  // fails for any real reversal, e.g. an arm joint (c ~ 0.1-0.5 m/rad, v ~ 4.6 rad/s: ~1e-3 m).
  EXPECT_LT(worst_increase, 1e-5);
  // The rises do not accumulate: the phase ends at its least value (to the same 1e-5 m).
  EXPECT_LT(least - least_seen, 1e-5);
  EXPECT_EQ(increases, 0);
  // Out of reach: it converges (the last tenth of the phase changes it by < 0.1 %) to a
  // clearly non-zero value, left as the hand level's slack.
  EXPECT_GT(least, 0.05);
  EXPECT_LT(before - least, 1e-3 * least);
  EXPECT_GT(s[static_cast<size_t>(sw - 1)].slack[static_cast<size_t>(hl)], 0.0);
  // Back within reach: converges to zero.
  EXPECT_GT(e(sw), 0.05);
  EXPECT_LT(warm_->final_hand_error, 1e-4);
}

TEST_F(PaperScenario, WarmStartedAndColdSolvesGiveTheSameTrajectory) {
  ASSERT_EQ(warm_->steps.size(), cold_->steps.size());
  // 1. Every step's problem on the warm trajectory, solved cold (no time warm
  //    start), gives the same slacks at every task level (the last, velocity
  //    minimisation, has w = u): the same lexicographic optimum. And the same u, except on the few steps where the hand level is
  //    numerically rank deficient at its least-error point: there several u
  //    reach the same slacks within the solver's tolerances (the rank threshold
  //    decides), and the warm start keeps the previous step's active set.
  double worst_du = 0, worst_dw = 0;
  int first_du = -1, count_du = 0;
  for (const auto& r : warm_->steps) {
    worst_du = std::max(worst_du, r.cold_du);
    worst_dw = std::max(worst_dw, r.cold_dw);
    if (r.cold_du > 1e-6) {
      ++count_du;
      if (first_du < 0) first_du = r.step;
    }
  }
  if (first_du >= 0) {
    const auto& r = warm_->steps[static_cast<size_t>(first_du)];
    std::printf("u differs (%d steps) first at step %d: hand error %.6f, iterations %d, active %s\n", count_du, first_du,
                r.task_error[static_cast<size_t>(warm_->hand_index)], r.iterations, r.active_rows.c_str());
  }
  // 2. The closed loops with and without the time warm start: the same trajectory
  //    to rounding until the first such step; after it, q may drift apart in
  //    directions that no task sees (no posture task: the velocity level leaves
  //    them to the history of the rank decisions), but every task error stays the same.
  double worst_q_before = 0, worst_q = 0, worst_task = 0;
  double warm_it = 0, cold_it = 0;
  for (size_t i = 0; i < warm_->steps.size(); ++i) {
    const auto& w = warm_->steps[i];
    const auto& c = cold_->steps[i];
    const double d = (w.q - c.q).cwiseAbs().maxCoeff();
    if (first_du < 0 || w.step <= first_du) worst_q_before = std::max(worst_q_before, d);
    worst_q = std::max(worst_q, d);
    for (size_t t = 0; t < w.task_error.size(); ++t)
      worst_task = std::max(worst_task, std::abs(w.task_error[t] - c.task_error[t]));
    warm_it += w.iterations;
    cold_it += c.iterations;
  }
  const double n = static_cast<double>(warm_->steps.size());
  std::printf("same problem: max |w_warm - w_cold| %.3e, max |u_warm - u_cold| %.3e; closed loops: max |q_warm - "
              "q_cold| %.3e up to the first differing step, %.3e in all, max task error difference %.3e; "
              "iterations per step: warm %.2f, cold %.2f\n",
              worst_dw, worst_du, worst_q_before, worst_q, worst_task, warm_it / n, cold_it / n);
  // Measured (4000 steps): slacks equal to 7e-9; u differs on 2 steps; q equal to 2e-14 before
  // the first; task errors within 2.1e-4 (m, rad) over the whole run.
  EXPECT_LT(worst_dw, 1e-6);
  EXPECT_LE(count_du, static_cast<int>(warm_->steps.size()) / 500);
  EXPECT_LT(worst_q_before, 1e-6);
  EXPECT_LT(worst_task, 1e-3);
  EXPECT_LT(warm_it, cold_it);  // the point of the warm start
}

// Self-collision variant: same target across the torso, self-collision above / below reaching.
struct CollisionRuns {
  Scenario above, below;
  RunOutput a, b;
  double amin = 1e9, bmin = 1e9, a_excess = 0;
  double amin_all = 1e9;  // over every damped pair (legs included), not only the arm's
};
const CollisionRuns& collisionRuns() {
  static const CollisionRuns runs = [] {
    CollisionRuns c;
    c.above = hqp::paper::loadScenario(dataFile("paper_short_selfcollision_scenario.json"));
    c.below = hqp::paper::loadScenario(dataFile("paper_short_selfcollision_below_scenario.json"));
    RunOptions o;
    o.keep_q = false;
    c.a = hqp::paper::runScenario(c.above, o);
    c.b = hqp::paper::runScenario(c.below, o);
    for (const auto& r : c.a.steps) {
      c.amin = std::min(c.amin, r.min_distance_watch);
      c.amin_all = std::min(c.amin_all, r.min_distance);
      c.a_excess = std::max(c.a_excess, r.max_limit_excess);
    }
    for (const auto& r : c.b.steps) c.bmin = std::min(c.bmin, r.min_distance_watch);
    std::printf("self-collision above reaching: min arm distance %.6f m (all pairs %.6f; d_s %.4f), "
                "hand error %.4f m\n"
                "self-collision below reaching: min arm distance %.6f m, hand error %.4f m\n",
                c.amin, c.amin_all, c.above.collision.params.d_s, c.a.final_hand_error, c.bmin, c.b.final_hand_error);
    return c;
  }();
  return runs;
}

TEST(PaperSelfCollision, MovingSelfCollisionBelowReachingChangesTheOutcomeAsTheHierarchySays) {
  const CollisionRuns& c = collisionRuns();
  for (const auto& r : c.a.steps) ASSERT_EQ(r.status, hqp::Status::Optimal) << "above, step " << r.step;
  EXPECT_LE(c.a_excess, 1e-12);
  // Above reaching: the arm never enters the torso. Below: reaching wins, the arm goes through
  // (negative distance) and the hand ends closer to its target.
  EXPECT_GT(c.amin, 0.0);
  EXPECT_LT(c.bmin, 0.0);
  EXPECT_LT(c.bmin, c.amin - 0.005);
  EXPECT_LT(c.b.final_hand_error, c.a.final_hand_error);
}

// Above reaching the dampers hold the arm at d_s. Every sample counts: the minimum over all
// recorded steps of the minimum over the pairs with an arm body. The damper rows are the
// supporting-plane rows (geometry::fillPlaneDamperRows): with a single witness row per pair the
// gripper's two end vertices alternated as GJK's witness on the torso hull and the distance went
// to 3.0 mm (docs/paper-reproduction.md). Tolerance 0.1 mm: the rows are first order in dt u, so
// at d = d_s, where they allow no approach, the second-order motion of one 1 ms step (~1e-7 m)
// is what the damper corrects at rate xi / (d_i - d_s): measured 1.2 um below d_s on the arm,
// 22 um on the legs (leg_left_3_link - leg_right_3_link, which the whole-body motion also presses).
TEST(PaperSelfCollision, MinimumDistanceStaysAboveTheSafetyDistance) {
  const CollisionRuns& c = collisionRuns();
  const double d_s = c.above.collision.params.d_s;
  EXPECT_GE(c.amin, d_s - 1e-4);
  EXPECT_GE(c.amin_all, d_s - 1e-4);
  EXPECT_LT(c.amin, d_s + 1e-3);  // and the scenario does press the arm against the torso
}

}  // namespace
