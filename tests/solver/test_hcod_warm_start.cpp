// Warm starts of the HCOD solver (paper Sec. X and XI) change the path, never
// the answer:
//   - along random trajectories, time-warm-started results equal cold results
//     (violations per level within the spec tolerance, x within 1e-7 relative);
//   - a 1,000-step trajectory where inequality rows appear and disappear
//     (stable row_ids): every step Optimal, cold == warm on every step, KKT
//     certificate (minimum norm included) on every step;
//   - layout changes (n, level count, row counts) fall back to a cold solve;
//   - level_warm_start = false ("from scratch") gives the same results;
//   - the time warm start needs fewer active-set iterations than cold solves;
//   - the implicit replay's guesses, and its giving up when they cannot suffice.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hqp/baselines.hpp"
#include "hqp/hcod_solver.hpp"
#include "data_paths.hpp"
#include "hqp/hlsp_json.hpp"
#include "kkt_certificate.hpp"
#include "random_hlsp.hpp"

namespace hqp::test {
namespace {

double relativeDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / (1.0 + std::max(a.norm(), b.norm()));
}

SolverOptions coldOptions() {
  SolverOptions o;
  o.time_warm_start = false;
  return o;
}

/// Empty when the two results agree (both Optimal, violations by the spec rule,
/// x within x_tolerance relative).
std::string sameResult(const Problem& p, const Result& a, const Result& b, double x_tolerance = 1e-7) {
  if (a.status != Status::Optimal) return std::string("first: status ") + toString(a.status) + " " + a.message;
  if (b.status != Status::Optimal) return std::string("second: status ") + toString(b.status) + " " + b.message;
  const ViolationComparison cmp = compareViolations(p, a.w, b.w);
  if (!cmp.agree) return "violations differ: " + cmp.message;
  const double dx = relativeDistance(a.u, b.u);
  if (dx > x_tolerance) {
    std::ostringstream os;
    os << "x differs by " << dx << " (relative)";
    return os.str();
  }
  return {};
}

/// Humanoid-like layout: joint-limit bounds on most variables, collision-like
/// one-sided inequalities, then CoM, feet, hand (sometimes out of reach) tasks.
RandomTrajectoryOptions humanoidTrajectory(int n, int steps, double toggle) {
  RandomTrajectoryOptions t;
  t.problem.n = n;
  t.problem.bounds_level_vars = n - n / 6;
  RandomLevelSpec collisions{20, 20, 0, 1.0};  // one-sided below (two_sided_fraction = 0)
  t.problem.levels = {collisions, {6, 6, 0, 0.0}, {3, 3, 0, 0.0}, {6, 4, 2, 0.0}, {12, 8, 4, 0.3}};
  t.problem.two_sided_fraction = 0.0;
  t.problem.activity = 0.3;
  t.problem.conflict_noise = 0.2;
  t.steps = steps;
  t.dt = 0.01;
  t.drift = 0.3;
  t.toggle_probability = toggle;
  return t;
}

struct TrajectoryStats {
  int steps = 0;
  long warm_iterations = 0, cold_iterations = 0;
  int mismatches = 0, not_optimal = 0, kkt_failures = 0, certified = 0;
  std::vector<std::string> first;
  void note(int step, const std::string& what) {
    if (first.size() < 6) first.push_back("step " + std::to_string(step) + ": " + what);
  }
  std::string report() const {
    std::ostringstream os;
    for (const std::string& s : first) os << "  " << s << "\n";
    return os.str();
  }
};

TrajectoryStats runTrajectory(const std::vector<Problem>& steps, const SolverOptions& warm_options, int kkt_every) {
  TrajectoryStats st;
  HcodSolver warm(warm_options);
  SolverOptions cold_options = warm_options;
  cold_options.time_warm_start = false;
  HcodSolver cold(cold_options);
  KktOptions kkt;
  kkt.check_minimum_norm = true;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const Problem& p = steps[s];
    ++st.steps;
    const Result& rw = warm.solve(p);
    const Result& rc = cold.solve(p);
    st.warm_iterations += rw.iterations;
    st.cold_iterations += rc.iterations;
    if (rw.status != Status::Optimal || rc.status != Status::Optimal) {
      ++st.not_optimal;
      st.note(static_cast<int>(s), std::string("warm ") + toString(rw.status) + ", cold " + toString(rc.status));
      continue;
    }
    if (const std::string why = sameResult(p, rw, rc); !why.empty()) {
      ++st.mismatches;
      st.note(static_cast<int>(s), "warm vs cold: " + why);
    }
    if (kkt_every > 0 && s % kkt_every == 0) {
      ++st.certified;
      const KktReport report = checkKkt(p, rw.u, kkt);
      if (!report.pass) {
        ++st.kkt_failures;
        st.note(static_cast<int>(s), "KKT: " + report.summary());
      }
    }
  }
  return st;
}

void expectClean(const TrajectoryStats& st, const std::string& what) {
  EXPECT_EQ(st.not_optimal, 0) << what << "\n" << st.report();
  EXPECT_EQ(st.mismatches, 0) << what << "\n" << st.report();
  EXPECT_EQ(st.kkt_failures, 0) << what << "\n" << st.report();
}

TEST(HcodWarmStart, WarmEqualsColdAlongRandomTrajectories) {
  long warm = 0, cold = 0;
  for (std::uint32_t seed = 1; seed <= 24; ++seed) {
    std::mt19937 rng(seed);
    RandomTrajectoryOptions t;
    t.problem = randomLayout(rng, 6, 30, /*equality_only=*/false, 6);
    t.problem.inequality_fraction = std::uniform_real_distribution<double>(0.3, 0.8)(rng);
    t.problem.activity = 0.5;
    t.problem.conflict_noise = seed % 3 == 0 ? 0.0 : 0.3;
    t.problem.bounds_level_vars = seed % 2 == 0 ? t.problem.n : 0;
    t.steps = 120;
    t.dt = 0.02;
    t.drift = 0.3;
    const std::vector<Problem> steps = randomTrajectory(t, rng);
    const TrajectoryStats st = runTrajectory(steps, SolverOptions{}, 10);
    expectClean(st, "trajectory seed " + std::to_string(seed));
    warm += st.warm_iterations;
    cold += st.cold_iterations;
  }
  EXPECT_LT(warm, cold) << "warm " << warm << " cold " << cold;
}

TEST(HcodWarmStart, WarmEqualsColdOnHumanoidTrajectories) {
  for (std::uint32_t seed = 100; seed < 106; ++seed) {
    const std::vector<Problem> steps = randomTrajectory(humanoidTrajectory(36, 200, 0.0), seed);
    const TrajectoryStats st = runTrajectory(steps, SolverOptions{}, 5);
    expectClean(st, "humanoid seed " + std::to_string(seed));
  }
}

TEST(HcodWarmStart, ThousandStepsWithRowsAppearingAndDisappearing) {
  const std::uint32_t seed = 777;
  const std::vector<Problem> steps = randomTrajectory(humanoidTrajectory(30, 1000, 0.03), seed);
  ASSERT_EQ(steps.size(), 1000u);
  // The trajectory really makes rows come and go, with stable ids.
  int layout_changes = 0, appeared = 0, disappeared = 0;
  for (std::size_t s = 1; s < steps.size(); ++s) {
    const Level& before = steps[s - 1].levels[1];
    const Level& now = steps[s].levels[1];
    ASSERT_EQ(now.row_ids.size(), static_cast<std::size_t>(now.rows()));
    if (before.rows() != now.rows()) ++layout_changes;
    for (std::int64_t id : now.row_ids)
      appeared += std::find(before.row_ids.begin(), before.row_ids.end(), id) == before.row_ids.end();
    for (std::int64_t id : before.row_ids)
      disappeared += std::find(now.row_ids.begin(), now.row_ids.end(), id) == now.row_ids.end();
  }
  EXPECT_GT(layout_changes, 200);
  EXPECT_GT(appeared, 200);
  EXPECT_GT(disappeared, 200);

  const TrajectoryStats st = runTrajectory(steps, SolverOptions{}, /*kkt_every=*/1);
  EXPECT_EQ(st.steps, 1000);
  EXPECT_EQ(st.certified, 1000);
  expectClean(st, "1000-step toggling trajectory, seed 777");
  EXPECT_LT(st.warm_iterations, st.cold_iterations);
}

TEST(HcodWarmStart, LayoutChangesFallBackToColdSolve) {
  // One solver, warm starts on, through problems of unrelated layouts: other
  // n, other level counts, other row counts, levels without rows, and back.
  HcodSolver warm;
  HcodSolver cold(coldOptions());
  std::mt19937 rng(4242);
  int solved = 0;
  std::vector<std::string> failures;
  for (int c = 0; c < 120; ++c) {
    RandomHlspOptions o = randomLayout(rng, 3, 25, c % 5 == 0, 5);
    o.bounds_level_vars = c % 3 == 0 ? o.n : 0;
    Problem p = randomHlsp(o, rng);
    if (c % 7 == 3) p.levels.insert(p.levels.begin() + 1 % p.levels.size(), Level("empty", p.n));
    // Repeat some problems (warm start does apply), others once (it must not).
    const int repeats = c % 4 == 0 ? 3 : 1;
    for (int r = 0; r < repeats; ++r) {
      const Result& rw = warm.solve(p);
      const Result& rc = cold.solve(p);
      ++solved;
      if (const std::string why = sameResult(p, rw, rc); !why.empty() && failures.size() < 6)
        failures.push_back("case " + std::to_string(c) + " n=" + std::to_string(p.n) + ": " + why);
    }
  }
  EXPECT_GT(solved, 150);
  EXPECT_TRUE(failures.empty()) << [&] {
    std::string s;
    for (auto& f : failures) s += f + "\n";
    return s;
  }();
}

TEST(HcodWarmStart, LayoutChangeInsideATrajectory) {
  // A warm solver following trajectory A, then trajectory B (another n and
  // level count), then A again: each switch is a cold solve, then warm again.
  const std::vector<Problem> a = randomTrajectory(humanoidTrajectory(30, 40, 0.0), std::uint32_t{9});
  const std::vector<Problem> b = randomTrajectory(humanoidTrajectory(18, 40, 0.05), std::uint32_t{10});
  HcodSolver warm;
  HcodSolver cold(coldOptions());
  int failures = 0;
  std::string first;
  for (const std::vector<Problem>* traj : {&a, &b, &a, &b}) {
    for (const Problem& p : *traj) {
      const Result& rw = warm.solve(p);
      const Result& rc = cold.solve(p);
      if (const std::string why = sameResult(p, rw, rc); !why.empty()) {
        if (failures++ == 0) first = why;
      }
    }
  }
  EXPECT_EQ(failures, 0) << first;
}

TEST(HcodWarmStart, FromScratchGivesTheSameResults) {
  SolverOptions scratch;
  scratch.level_warm_start = false;
  SolverOptions scratch_cold = scratch;
  scratch_cold.time_warm_start = false;
  int cases = 0, failures = 0;
  std::string first;
  for (std::uint32_t seed = 300; seed < 310; ++seed) {
    std::mt19937 rng(seed);
    RandomTrajectoryOptions t;
    t.problem = randomLayout(rng, 8, 30, /*equality_only=*/seed % 5 == 0, 6);
    t.problem.bounds_level_vars = seed % 2 == 0 ? t.problem.n / 2 : 0;
    t.steps = 60;
    t.drift = 0.3;
    t.dt = 0.03;
    t.toggle_probability = seed % 3 == 0 ? 0.03 : 0.0;
    const std::vector<Problem> steps = randomTrajectory(t, rng);
    HcodSolver def;                        // level + time warm start
    HcodSolver def_cold(coldOptions());    // level warm start only
    HcodSolver from_scratch(scratch);      // time warm start only
    HcodSolver from_scratch_cold(scratch_cold);
    CascadeSolver cascade;
    for (const Problem& p : steps) {
      ++cases;
      const Result r0 = def.solve(p);
      const Result r1 = def_cold.solve(p);
      const Result r2 = from_scratch.solve(p);
      const Result r3 = from_scratch_cold.solve(p);
      const Result rc = cascade.solve(p);
      for (const Result* r : {&r1, &r2, &r3, &rc}) {
        if (const std::string why = sameResult(p, r0, *r, r == &rc ? 1e-6 : 1e-7); !why.empty()) {
          if (failures++ == 0) first = "seed " + std::to_string(seed) + " " + p.name + ": " + why;
        }
      }
    }
  }
  EXPECT_EQ(cases, 600);
  EXPECT_EQ(failures, 0) << first;
}

TEST(HcodWarmStart, WarmTrajectoryUsesFewerIterations) {
  long warm_total = 0, cold_total = 0;
  for (std::uint32_t seed = 500; seed < 505; ++seed) {
    const std::vector<Problem> steps = randomTrajectory(humanoidTrajectory(36, 300, 0.0), seed);
    const TrajectoryStats st = runTrajectory(steps, SolverOptions{}, 0);
    expectClean(st, "humanoid seed " + std::to_string(seed));
    EXPECT_LT(st.warm_iterations, st.cold_iterations) << "seed " << seed;
    warm_total += st.warm_iterations;
    cold_total += st.cold_iterations;
  }
  // A real saving, not a tie broken by one iteration. Measured: warm 33,395
  // against cold 127,520 (26%): most steps are certified by the replay of the
  // remembered active set (one iteration), the others resume the search at the
  // first stage whose certificate fails.
  EXPECT_LT(warm_total, 0.4 * cold_total) << "warm " << warm_total << " cold " << cold_total;
  std::printf("iterations over 5 x 300 humanoid steps: warm %ld, cold %ld\n", warm_total, cold_total);
}

TEST(HcodWarmStart, ResetMakesTheNextSolveCold) {
  const std::vector<Problem> steps = randomTrajectory(humanoidTrajectory(36, 30, 0.0), std::uint32_t{61});
  HcodSolver warm;
  HcodSolver cold(coldOptions());
  for (std::size_t s = 0; s < steps.size(); ++s) {
    if (s % 10 == 5) warm.reset();
    const Result& rw = warm.solve(steps[s]);
    const Result& rc = cold.solve(steps[s]);
    EXPECT_EQ(sameResult(steps[s], rw, rc), "") << "step " << s;
    if (s % 10 == 5) {
      EXPECT_EQ(rw.iterations, rc.iterations) << "after reset, step " << s << " must be a cold solve";
    }
  }
}

/// Layouts for the re-solve test: with and without a joint-limit level, with
/// the collision-like level made of inequalities or of equalities.
Problem resolveProblem(bool bounds, bool collision_inequalities, std::uint32_t seed) {
  RandomHlspOptions o;
  o.n = 36;
  o.bounds_level_vars = bounds ? 30 : 0;
  o.levels = {{20, 20, 0, collision_inequalities ? 1.0 : 0.0}, {6, 6, 0, 0.0}, {3, 3, 0, 0.0}, {6, 4, 2, 0.0}, {12, 8, 4, 0.3}};
  o.two_sided_fraction = 0.0;
  o.activity = 0.3;
  o.conflict_noise = 0.2;
  return randomHlsp(o, seed);
}

TEST(HcodWarmStart, ResolvingASmallProblemIsNotDearerThanCold) {
  // One level, n = 4: an equality and three one-sided inequalities (random
  // draw, probe seed 514), optimum with row 1 (equality) and row 2 (upper) held.
  Problem p;
  p.n = 4;
  Level L("only", 4);
  L.A.resize(4, 4);
  L.A << -0.30784331186231501, 0.71797326305534248, 0.34966139251396966, 0.51718835975348187,
      -0.86762356421582154, 0.01371631041497774, -0.074879464716449975, -0.49135962330029925,
      -0.87110173439441496, 0.4696290086296187, 0.039185089507521531, -0.13818426592377009,
      0.83970831001700741, -0.48719836959962293, 0.011778077962366204, 0.23955997083687217;
  L.lb.resize(4);
  L.ub.resize(4);
  L.lb << -1.1996904510677595, 1.1042205937838372, -kInf, -kInf;
  L.ub << kInf, 1.1042205937838372, 0.74983702537214969, -0.24598250889253298;
  p.levels.push_back(L);
  HcodSolver warm;
  const Result cold = warm.solve(p);
  ASSERT_EQ(cold.status, Status::Optimal);
  const Result& again = warm.solve(p);
  ASSERT_EQ(again.status, Status::Optimal);
  EXPECT_EQ(sameResult(p, cold, again), "");
  EXPECT_LE(again.iterations, cold.iterations) << "warm re-solve of the same problem";
  EXPECT_EQ(again.iterations, 1) << "the remembered active set is certified by one replay";
}

TEST(HcodWarmStart, ResolvingTheSameProblemIsNearlyFree) {
  // Sec. XI: started from the previous optimum's active set, an unchanged
  // problem needs no active-set change: the replay decomposes the remembered
  // set once and certifies it (one iteration, no active-set change).
  for (bool bounds : {false, true}) {
    for (bool collision_inequalities : {false, true}) {
      for (std::uint32_t seed : {500u, 501u, 502u}) {
        const Problem p = resolveProblem(bounds, collision_inequalities, seed);
        HcodSolver warm;
        const Result cold = warm.solve(p);
        ASSERT_EQ(cold.status, Status::Optimal);
        const Result& again = warm.solve(p);
        ASSERT_EQ(again.status, Status::Optimal);
        EXPECT_EQ(sameResult(p, cold, again), "");
        EXPECT_EQ(again.iterations, 1)
            << "bounds " << bounds << ", collision inequalities " << collision_inequalities << ", seed " << seed
            << ": cold " << cold.iterations << " iterations, warm re-solve of the same problem " << again.iterations;
      }
    }
  }
}

TEST(HcodWarmStart, LoopProblemWithABorderlineLexicographicMultiplier) {
  // A problem of the TALOS control loop (tests/data/loop_problems/README.md):
  // the search releases a joint-limit row at the posture stage because the
  // hand level's multiplier on it is inside the tolerance, and re-solving
  // the same problem must still be certified by the replay. It searched
  // again at every control step (9 iterations) when the certificates used
  // the search's threshold for the lexicographic rule.
  Problem p;
  std::string why;
  ASSERT_TRUE(readOneProblem("loop_problems/talos_joint_at_limit.jsonl", p, why)) << why;
  SolverOptions options;
  options.compute_multipliers = false;  // as in the control loop
  HcodSolver warm(options);
  const Result cold = warm.solve(p);
  ASSERT_EQ(cold.status, Status::Optimal) << cold.message;
  KktOptions kkt;
  kkt.check_minimum_norm = true;
  const KktReport report = checkKkt(p, cold.u, kkt);
  EXPECT_TRUE(report.pass) << report.summary();
  const Result cascade = CascadeSolver().solve(p);
  ASSERT_EQ(cascade.status, Status::Optimal);
  const ViolationComparison vs_cascade = compareViolations(p, cascade.w, cold.w);
  EXPECT_TRUE(vs_cascade.agree) << vs_cascade.message;
  for (int again = 0; again < 3; ++again) {
    const Result& r = warm.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << r.message;
    EXPECT_EQ(sameResult(p, cold, r), "") << "re-solve " << again;
    // The first replay lacks the released row (the cold search ended without
    // it) and adds it as one guess; the certified set is remembered.
    EXPECT_EQ(r.iterations, again == 0 ? 2 : 1) << "re-solve " << again << ": cold " << cold.iterations << " iterations";
    EXPECT_EQ(r.warm_start, WarmStart::CertifiedImplicit) << "re-solve " << again;
  }
}

/// n joint-limit bounds |u_i| <= 1 above the posture u = t, with t_i = 1 + 0.1 (i + 1)
/// beyond the limit for i < beyond, 0.5 elsewhere: the optimum holds exactly
/// `beyond` bounds at their upper side.
Problem postureBeyondLimits(int n, int beyond) {
  Problem p;
  p.n = n;
  Level limits("joint_limits", n);
  limits.A = Eigen::MatrixXd::Identity(n, n);
  limits.lb = Eigen::VectorXd::Constant(n, -1.0);
  limits.ub = Eigen::VectorXd::Constant(n, 1.0);
  p.levels.push_back(limits);
  Level posture("posture", n);
  posture.A = Eigen::MatrixXd::Identity(n, n);
  posture.lb = Eigen::VectorXd::Constant(n, 0.5);
  for (int i = 0; i < beyond; ++i) posture.lb[i] = 1.0 + 0.1 * (i + 1);
  posture.ub = posture.lb;
  p.levels.push_back(posture);
  return p;
}

TEST(HcodWarmStart, ImplicitReplayGivesUpWhenViolatedRowsOutnumberItsGuesses) {
  // The previous step held no bound; at this step `beyond` bounds are
  // violated at the replayed point. The implicit replay adds one violated row
  // per guess (6 guesses: ActiveSearch::kImplicitGuesses), each certified
  // again (one iteration each). When more rows are violated than it has
  // guesses left it gives up at once (d4afd08) and the search takes over,
  // instead of spending its guesses for nothing: measured without that rule,
  // beyond + 8 iterations where it now takes beyond + 4 (the cold solve:
  // beyond + 3).
  constexpr int kGuesses = 6;
  const int n = 10;
  for (int beyond = 0; beyond <= 8; ++beyond) {
    HcodSolver warm;
    HcodSolver cold(coldOptions());
    ASSERT_EQ(warm.solve(postureBeyondLimits(n, 0)).status, Status::Optimal);
    const Problem p = postureBeyondLimits(n, beyond);
    const Result& rw = warm.solve(p);
    const Result& rc = cold.solve(p);
    ASSERT_EQ(sameResult(p, rw, rc), "") << beyond << " bounds beyond";
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(rw.u[i], i < beyond ? 1.0 : 0.5, 1e-12) << beyond << " bounds beyond, u[" << i << "]";
    if (beyond <= kGuesses) {
      EXPECT_EQ(rw.warm_start, WarmStart::CertifiedImplicit) << beyond << " bounds beyond";
      EXPECT_EQ(rw.iterations, 1 + beyond) << beyond << " bounds beyond: one factorisation per guess";
    } else {
      EXPECT_EQ(rw.warm_start, WarmStart::Searched) << beyond << " bounds beyond";
      EXPECT_LE(rw.iterations, rc.iterations + 1)
          << beyond << " bounds beyond: the replay gives up after one factorisation (cold " << rc.iterations << ")";
    }
  }
}

/// Two variables: u2 <= 1 (a bound) and u2 - u1 <= 0 (a dense row) at the top
/// level, a posture level u = t below. With t inside both the optimum is t
/// and no row is held.
Problem postureBehindTwoRows(const Eigen::Vector2d& t) {
  Problem p;
  p.n = 2;
  Level limits("limits", 2);
  limits.A = (Eigen::Matrix2d() << 0.0, 1.0, -1.0, 1.0).finished();
  limits.lb = Eigen::Vector2d::Constant(-kInf);
  limits.ub = Eigen::Vector2d(1.0, 0.0);
  p.levels.push_back(limits);
  Level posture("posture", 2);
  posture.A = Eigen::Matrix2d::Identity();
  posture.lb = t;
  posture.ub = t;
  p.levels.push_back(posture);
  return p;
}

TEST(HcodWarmStart, ImplicitReplayGuessesTheRowCrossedFirstFromThePreviousOptimum) {
  // Previous step: t = (1, 0), no row held. This step: t = (2, 5), whose
  // projection (2, 1) holds the bound only. At the replayed point (t) the
  // dense row is the more violated (3 against 2, relative to 1 + |bound|),
  // but it holds at the optimum: guessed first, it costs a guess and then a
  // release ({row 1}, {rows 0, 1}, {row 0}: 4 factorisations, measured before
  // the guess took the first row crossed). On the segment from the previous
  // optimum (1, 0) to (2, 5) the bound is crossed first (at 1/5, the dense row
  // at 1/4): one guess, certified by the second factorisation.
  HcodSolver warm;
  HcodSolver cold(coldOptions());
  ASSERT_EQ(warm.solve(postureBehindTwoRows(Eigen::Vector2d(1.0, 0.0))).status, Status::Optimal);
  const Problem p = postureBehindTwoRows(Eigen::Vector2d(2.0, 5.0));
  const Result& rw = warm.solve(p);
  const Result& rc = cold.solve(p);
  ASSERT_EQ(sameResult(p, rw, rc), "");
  EXPECT_NEAR(rw.u[0], 2.0, 1e-12);
  EXPECT_NEAR(rw.u[1], 1.0, 1e-12);
  ASSERT_EQ(rw.active[0].size(), 1u);
  EXPECT_EQ(rw.active[0][0].row, 0);
  EXPECT_EQ(rw.warm_start, WarmStart::CertifiedImplicit);
  EXPECT_EQ(rw.iterations, 2) << "one factorisation for the remembered set, one for the guess";
}

/// Six variables with joint limits |u_i| <= b_i, a 4-row task over them
/// (unreachable once limits hold: a conflict) and a posture level u = t: two
/// consecutive steps of a drifting trajectory, found by a random search of
/// such trajectories (values as printed).
struct TwoSteps {
  double b[6];
  double A[2][24];  // row-major 4 x 6, per step
  double e[2][4];
  double t[2][6];
};

Problem taskBetweenLimitsAndPosture(const TwoSteps& d, int step) {
  Problem p;
  p.n = 6;
  Level limits("limits", 6);
  limits.A = Eigen::MatrixXd::Identity(6, 6);
  limits.ub = Eigen::Map<const Eigen::VectorXd>(d.b, 6);
  limits.lb = -limits.ub;
  p.levels.push_back(limits);
  Level task("task", 6);
  task.A = Eigen::Map<const Eigen::Matrix<double, 4, 6, Eigen::RowMajor>>(d.A[step]);
  task.lb = task.ub = Eigen::Map<const Eigen::VectorXd>(d.e[step], 4);
  p.levels.push_back(task);
  Level posture("posture", 6);
  posture.A = Eigen::MatrixXd::Identity(6, 6);
  posture.lb = posture.ub = Eigen::Map<const Eigen::VectorXd>(d.t[step], 6);
  p.levels.push_back(posture);
  return p;
}

/// Solves step 0 and then step 1 with one solver, step 1 cold as well;
/// checks that both agree (and with the cascade), returns step 1's warm result.
Result warmSecondStep(const TwoSteps& d) {
  HcodSolver warm;
  HcodSolver cold(coldOptions());
  const Result& r0 = warm.solve(taskBetweenLimitsAndPosture(d, 0));
  EXPECT_EQ(r0.status, Status::Optimal) << r0.message;
  const Problem p = taskBetweenLimitsAndPosture(d, 1);
  const Result rw = warm.solve(p);
  const Result& rc = cold.solve(p);
  EXPECT_EQ(rc.status, Status::Optimal) << rc.message;
  EXPECT_EQ(sameResult(p, rw, rc), "");
  const ViolationComparison vs_cascade = compareViolations(p, CascadeSolver().solve(p).w, rw.w);
  EXPECT_TRUE(vs_cascade.agree) << vs_cascade.message;
  return rw;
}

constexpr TwoSteps kReleasedLimitCrossedAgain = {
    {1.1495710514477879, 1.1719449989721409, 0.25571469314786632, 0.64171092147920006, 0.68089353630695038,
     1.118235472965581},
    {{0.089836119780636353, -1.027396680369282, -0.3259721316217602, -0.63076424708193679, 0.26745577308908602,
      1.0320434645549823, 0.39629644483815091, 1.3821475791803755, 2.0678838750131905, 1.0276460388219522,
      1.6544296403703369, -0.31666103204713358, -0.53391563276512477, -0.99680623578061955, -0.88470391494999601,
      0.1229385729943698, 0.87479185248141822, -0.90211293065594533, -1.3483265274571754, 0.011844840097896436,
      0.2046748201030559, -1.3041026233743886, 2.1773659072454001, 0.95860395567621415},
     {0.088586997017413127, -1.0533922576669319, -0.3236960787517863, -0.60063723514545564, 0.24407998763745675,
      1.0381828525680854, 0.39840785893178604, 1.3842690408812672, 2.0639524538763956, 0.99981904842956815,
      1.6504888539479574, -0.30008994697780655, -0.52801240689397988, -0.98923616979533369, -0.86207464774365861,
      0.10742153108393601, 0.87087391725870322, -0.91027936659424213, -1.3652481247430797, 0.018359365998154686,
      0.19876943151895687, -1.3324630337906169, 2.1854230593113217, 0.97862160930216613}},
    {{2.2475523467971366, 0.77471442915538624, 0.24131715086939165, 1.507600334495534},
     {2.1727046458859096, 0.40038074707329385, 0.036479519386980686, 1.2317990664518499}},
    {{-0.14657721333082763, 3.3588619670364932, 1.8556484034750713, -0.44186181222183152, 0.060612698563388759,
      1.3458035192838951},
     {0.12034068139886389, 3.5021335683404589, 1.7399892650205782, -0.50345856457500526, 0.053643065804050261,
      1.4319852576716401}}};

constexpr TwoSteps kReleasedLimitCrossedBeforeAnotherSign = {
    {1.0140314060345517, 0.66992206175353219, 1.1302207014155392, 0.40021961037751375, 0.60179841380034726,
     1.1714013951972393},
    {{-1.8478437840664497, 0.26188787500689475, -2.3997792807981457, 1.0460139256874597, -0.47473290507295857,
      0.65758814984879432, -0.4108334656001475, 1.0729273092753433, 0.8778881945405399, -2.2224133061482427,
      0.43340020664962353, 0.53243303517243912, -1.0645345103571233, -0.57470636605756376, -0.35544145726098564,
      -1.6667143756084679, 1.1160838738615224, -0.83746682521845706, 0.12184596314696211, 0.20028990634145749,
      -0.93471823990417757, 0.41329632035842651, -0.61498705611030391, 0.82177951671679517},
     {-1.8520773824813108, 0.2556192924911766, -2.3980624570063473, 1.042608824397701, -0.46998660007472048,
      0.66706639195833706, -0.40905766498193058, 1.0735728038011516, 0.87769081905502777, -2.2255224439930221,
      0.43498414819210046, 0.53141712099537586, -1.0674247664527061, -0.57105797405833747, -0.35931704981153079,
      -1.6738247554572636, 1.1202179032864972, -0.83281787177938382, 0.11668936094421362, 0.20236099883104433,
      -0.93235935023342853, 0.41266798961674489, -0.6130415172418533, 0.81652515831048234}},
    {{-1.3332671510458769, 1.3837930675671721, 1.4333974339849753, -0.63654734459988516},
     {-1.1161466399585616, 0.92100806289908621, 1.0460479457540348, -0.478383107920134}},
    {{3.0442803700284067, -1.1167160912728087, -1.4313693148212239, 0.077124893853285137, -4.1330355056582793,
      0.063571267881859628},
     {2.7465575890533716, -1.0909936304835923, -1.6194570338048242, 0.49424314658285146, -4.0675229297147792,
      0.21335617388037575}}};

constexpr TwoSteps kReleasedLimitsAndAnotherCrossed = {
    {0.47693080121177367, 0.41426669868187349, 0.24322036729087521, 0.90868437997605467, 0.92732116019112265,
     0.96065136408243967},
    {{-2.1128375857330468, 0.96260547093946169, -0.0033899070279841403, 2.0780707021345117, 1.22078852686374,
      1.6748390370584931, -2.9352688602108445, 0.76992407508963545, 0.30320355360840356, -1.0294946616915381,
      -0.26977568648841127, 1.3013538618014195, -0.1169180707942967, 1.4640711366484924, 0.036357911259661868,
      -0.24496693309728609, 1.0945577276210809, 2.1439070600254788, 1.002445430859205, -0.017445787066291962,
      1.9820738947911511, 1.2780705867448319, -1.3563192891921367, -0.23334877416987382},
     {-2.1117846931459332, 0.96341716260059906, -0.0049261376442155114, 2.0801272754047004, 1.2216268079803549,
      1.6730763514192524, -2.9363475765907441, 0.77212228590226739, 0.30400071938666995, -1.0305960154312532,
      -0.27146620136947303, 1.3027818018559421, -0.11623252683109733, 1.4625587404090361, 0.034415096487936392,
      -0.24468799807522601, 1.0946336870199376, 2.1460474101393494, 1.001883634990357, -0.019207735385464775,
      1.9831614766338459, 1.2777436426512585, -1.3570282770692286, -0.23150604348654247}},
    {{-1.71961131582652, -1.0727580918459707, 1.5398174928006845, -2.252523033320819},
     {-1.7207316255729075, -0.82269482406680439, 1.1135491275602758, -2.2089768252020083}},
    {{3.3424980454866966, 3.5536673358090103, -0.4104741507435285, -1.0365577802241994, -0.36690649075371268,
      1.5083176858582381},
     {3.1016957938405079, 3.5129792813847787, -0.27249845117582405, -1.1971279406554056, -0.3319930715933791,
      1.6134442998346332}}};

TEST(HcodWarmStart, ImplicitReplayHoldsAReleasedRowAgainFromTheNextStage) {
  // The previous step held the limits of variables 4, 2 and 5 for the task.
  // At this step the task's multipliers release 4, then 2; the point then
  // crosses 4's limit again (the posture pushes through it) while 5 has a
  // wrong sign. The released row is held again, hard from the stage after
  // the one that released it (the posture's), then 5 is released: certified
  // by the 5th factorisation. With a released row never added again (before
  // 2026-12-22) the replay gives up and the search takes 11 iterations.
  const Result rw = warmSecondStep(kReleasedLimitCrossedAgain);
  ASSERT_EQ(rw.active[0].size(), 1u);
  EXPECT_EQ(rw.active[0][0].row, 4) << "the released limit, held again";
  EXPECT_EQ(rw.active[0][0].side, BoundSide::Upper);
  EXPECT_EQ(rw.warm_start, WarmStart::CertifiedImplicit);
  EXPECT_EQ(rw.iterations, 5) << "the remembered set and 4 guesses, one factorisation each";
}

TEST(HcodWarmStart, ImplicitReplayHoldsACrossedReleasedRowBeforeActingOnAnotherSign) {
  // The guesses release 3 and 4; then the point crosses 3's limit while 1
  // has a wrong sign. Holding 3 again first, then releasing 1, certifies the
  // set (5 factorisations). Releasing 1 first (wrong signs before crossed
  // rows, as for every other crossed row) spends the guesses on rows 5 and 3
  // and ends in a search of 14 iterations (measured).
  const Result rw = warmSecondStep(kReleasedLimitCrossedBeforeAnotherSign);
  EXPECT_EQ(rw.warm_start, WarmStart::CertifiedImplicit);
  EXPECT_EQ(rw.iterations, 5) << "the remembered set and 4 guesses, one factorisation each";
}

TEST(HcodWarmStart, ImplicitReplayGuessesAnotherCrossedRowBeforeAReleasedOne) {
  // The guesses release the limits of 0 and 4; the point then crosses 0's
  // limit and 2's. A released row sat at its bound at the previous optimum,
  // so it is always "crossed at once": guessed first, 0 comes back and the
  // replay gives up (then a search of 11 iterations, measured). Crossed rows
  // that no guess released come first: 2 is held and the set certified by
  // the 4th factorisation.
  const Result rw = warmSecondStep(kReleasedLimitsAndAnotherCrossed);
  EXPECT_EQ(rw.warm_start, WarmStart::CertifiedImplicit);
  EXPECT_EQ(rw.iterations, 4) << "the remembered set and 3 guesses, one factorisation each";
}

}  // namespace
}  // namespace hqp::test
