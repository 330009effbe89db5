// Robustness and reporting of the HCOD solver:
//   - invalid input (NaN/inf in A, NaN bounds, lb > ub, wrong sizes, n < 1, no
//     levels) gives status InvalidInput with a message naming level and row,
//     never a throw, and the solver keeps working afterwards;
//   - the iteration cap gives MaxIterations quickly with a finite u;
//   - damping: finite and smoother near a singular configuration, equal to the
//     Tikhonov solution on one level, and damping = 0 equal to the undamped
//     references;
//   - an infeasible highest level degrades to least violation, lower levels
//     are still solved in the remaining freedom;
//   - the minimum-norm solution when the optimum is not unique;
//   - levels with zero rows;
//   - rows added and removed between solves (Level::addRow/removeRow, row_ids)
//     without resetting the solver;
//   - the reported active set (rows and sides) against the rows at bounds;
//   - Result::lambda: stationarity A_k^T w_k + sum_{j<k} A_j^T lambda_j = 0 and
//     the signs of result.hpp.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "hqp/baselines.hpp"
#include "hqp/hcod_solver.hpp"
#include "kkt_certificate.hpp"
#include "random_hlsp.hpp"

namespace hqp::test {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

double relativeDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / (1.0 + std::max(a.norm(), b.norm()));
}

Level level(const std::string& name, const Eigen::MatrixXd& A, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub) {
  Level L;
  L.name = name;
  L.A = A;
  L.lb = lb;
  L.ub = ub;
  return L;
}

Level eq(const std::string& name, const Eigen::MatrixXd& A, const Eigen::VectorXd& b) { return level(name, A, b, b); }

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x[i++] = d;
  return x;
}

Eigen::MatrixXd mat(int rows, int cols, std::initializer_list<double> v) {
  Eigen::MatrixXd M(rows, cols);
  auto it = v.begin();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) M(i, j) = *it++;
  return M;
}

/// A valid 3-level problem (n = 4) that the invalid-input tests corrupt.
Problem validProblem() {
  Problem p;
  p.name = "valid";
  p.n = 4;
  p.levels.push_back(level("limits", Eigen::MatrixXd::Identity(4, 4), Eigen::VectorXd::Constant(4, -1),
                           Eigen::VectorXd::Constant(4, 1)));
  p.levels.push_back(eq("task", mat(2, 4, {1, 1, 0, 0, 0, 1, 1, 0}), vec({3, 0.5})));
  p.levels.push_back(level("posture", mat(3, 4, {1, 0, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1}), vec({-kInf, 0, 0.2}),
                           vec({0.1, kInf, 0.3})));
  return p;
}

bool kktMinimumNorm(const Problem& p, const Eigen::VectorXd& u, std::string* summary = nullptr) {
  KktOptions o;
  o.check_minimum_norm = true;
  const KktReport r = checkKkt(p, u, o);
  if (summary) *summary = r.summary();
  return r.pass;
}

// ------------------------------------------------------------ invalid input

struct InvalidCase {
  std::string what;
  Problem problem;
  std::vector<std::string> must_mention;  // substrings of the message
};

std::vector<InvalidCase> invalidCases() {
  std::vector<InvalidCase> cases;
  auto add = [&](std::string what, auto edit, std::vector<std::string> mention) {
    Problem p = validProblem();
    edit(p);
    cases.push_back({std::move(what), std::move(p), std::move(mention)});
  };
  add("NaN in A", [](Problem& p) { p.levels[2].A(1, 3) = kNaN; }, {"level 2", "row 1", "A"});
  add("+inf in A", [](Problem& p) { p.levels[1].A(0, 2) = kInf; }, {"level 1", "row 0", "A"});
  add("-inf in A", [](Problem& p) { p.levels[0].A(3, 3) = -kInf; }, {"level 0", "row 3", "A"});
  add("NaN in lb", [](Problem& p) { p.levels[2].lb[2] = kNaN; }, {"level 2", "row 2", "lb"});
  add("NaN in ub", [](Problem& p) { p.levels[0].ub[1] = kNaN; }, {"level 0", "row 1", "ub"});
  add("lb > ub", [](Problem& p) { p.levels[2].lb[0] = 0.5; p.levels[2].ub[0] = 0.1; }, {"level 2", "row 0"});
  add("lb > ub on an equality level", [](Problem& p) { p.levels[1].lb[1] = 1.0; }, {"level 1", "row 1"});
  add("lb = +inf", [](Problem& p) { p.levels[2].lb[1] = kInf; p.levels[2].ub[1] = kInf; }, {"level 2", "row 1", "lb"});
  add("ub = -inf", [](Problem& p) { p.levels[2].lb[0] = -kInf; p.levels[2].ub[0] = -kInf; }, {"level 2", "row 0", "ub"});
  add("A has too few columns", [](Problem& p) { p.levels[1].A = Eigen::MatrixXd::Ones(2, 3); }, {"level 1", "A"});
  add("A has too many columns", [](Problem& p) { p.levels[2].A = Eigen::MatrixXd::Ones(3, 5); }, {"level 2", "A"});
  add("lb too short", [](Problem& p) { p.levels[1].lb = vec({3}); }, {"level 1", "lb"});
  add("ub too long", [](Problem& p) { p.levels[2].ub = vec({1, 1, 1, 1}); }, {"level 2", "ub"});
  add("row_ids of the wrong length", [](Problem& p) { p.levels[2].row_ids = {7, 8}; }, {"level 2", "row_ids"});
  add("n = 0", [](Problem& p) { p.n = 0; }, {"n"});
  add("n < 0", [](Problem& p) { p.n = -3; }, {"n"});
  add("no levels", [](Problem& p) { p.levels.clear(); }, {"level"});
  return cases;
}

TEST(HcodRobustness, InvalidInputIsRefusedWithLevelAndRow) {
  HcodSolver solver;
  const Problem good = validProblem();
  const Result reference = [&] { HcodSolver s; return s.solve(good); }();
  ASSERT_EQ(reference.status, Status::Optimal);
  for (const InvalidCase& c : invalidCases()) {
    SCOPED_TRACE(c.what);
    Status status = Status::Optimal;
    std::string message;
    EXPECT_NO_THROW({
      const Result& r = solver.solve(c.problem);
      status = r.status;
      message = r.message;
    });
    EXPECT_EQ(status, Status::InvalidInput) << message;
    for (const std::string& m : c.must_mention) EXPECT_NE(message.find(m), std::string::npos) << "'" << m << "' not in: " << message;
    // The validator agrees, with the level and row as fields.
    const auto error = validate(c.problem);
    ASSERT_TRUE(error.has_value());
    // The solver is not left in a broken state: the next valid solve is right.
    const Result& r = solver.solve(good);
    EXPECT_EQ(r.status, Status::Optimal);
    EXPECT_LT(relativeDistance(r.u, reference.u), 1e-12);
  }
}

TEST(HcodRobustness, ValidationErrorCarriesLevelRowAndField) {
  Problem p = validProblem();
  p.levels[2].A(1, 3) = kNaN;
  auto e = validate(p);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->level, 2);
  EXPECT_EQ(e->row, 1);
  EXPECT_EQ(e->field, "A");
  p = validProblem();
  p.levels[1].lb[0] = 4.0;  // > ub = 3
  e = validate(p);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->level, 1);
  EXPECT_EQ(e->row, 0);
  // The level's name appears too.
  HcodSolver solver;
  EXPECT_NE(solver.solve(p).message.find("task"), std::string::npos) << solver.solve(p).message;
}

TEST(HcodRobustness, AWorkspaceLargerThanTheMachineIsRefused) {
  // n = 2,000,000 needs n x n matrices of 32 TB each: refused with the reason,
  // no std::bad_alloc, and the solver goes on.
  Problem huge;
  huge.n = 2000000;
  huge.levels.emplace_back("empty", huge.n);
  const auto error = validate(huge);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->field, "n");
  EXPECT_NE(error->message.find("GB of memory"), std::string::npos) << error->message;
  HcodSolver solver;
  Status status = Status::Optimal;
  EXPECT_NO_THROW(status = solver.solve(huge).status);
  EXPECT_EQ(status, Status::InvalidInput);
  EXPECT_EQ(solver.solve(validProblem()).status, Status::Optimal);
  // The sizes the solver is for pass.
  Problem big;
  big.n = 200;
  big.levels.emplace_back("empty", big.n);
  EXPECT_FALSE(validate(big).has_value());
}

TEST(HcodRobustness, InvalidInputAmidAWarmTrajectory) {
  // A warm-started solver meeting a bad problem mid-trajectory refuses it and
  // continues with correct results.
  RandomTrajectoryOptions t;
  t.problem.n = 12;
  t.problem.levels = {{4, 4, 0}, {5, 3, 1}, {6, 4, 2}};
  t.problem.bounds_level_vars = 12;
  t.steps = 30;
  const std::vector<Problem> steps = randomTrajectory(t, std::uint32_t{3});
  HcodSolver warm;
  SolverOptions cold_options;
  cold_options.time_warm_start = false;
  HcodSolver cold(cold_options);
  for (std::size_t s = 0; s < steps.size(); ++s) {
    if (s % 7 == 3) {
      Problem bad = steps[s];
      bad.levels[2].A(1, 2) = kNaN;
      EXPECT_EQ(warm.solve(bad).status, Status::InvalidInput);
    }
    const Result& rw = warm.solve(steps[s]);
    const Result& rc = cold.solve(steps[s]);
    ASSERT_EQ(rw.status, Status::Optimal) << s;
    EXPECT_LT(relativeDistance(rw.u, rc.u), 1e-7) << s;
  }
}

// ------------------------------------------------------------ iteration cap

/// A problem needing many active-set iterations: bounds on every variable that the tasks push
/// against, collision-like inequalities.
Problem manyIterationsProblem() {
  RandomHlspOptions o;
  o.n = 30;
  o.bounds_level_vars = 30;
  o.levels = {{15, 15, 0, 1.0}, {6, 6, 0, 0.0}, {12, 8, 4, 0.5}, {30, 30, 0, 0.0}};
  o.activity = 0.9;
  return randomHlsp(o, std::uint32_t{17});
}

TEST(HcodRobustness, IterationCapGivesMaxIterationsQuickly) {
  const Problem p = manyIterationsProblem();
  HcodSolver full;
  const Result reference = full.solve(p);
  ASSERT_EQ(reference.status, Status::Optimal);
  ASSERT_GT(reference.iterations, 6) << "the problem must need several iterations";
  for (int cap : {1, 2, 3, 5, reference.iterations / 2, reference.iterations - 1}) {
    SCOPED_TRACE("cap " + std::to_string(cap));
    SolverOptions opt;
    opt.max_iterations = cap;
    for (bool warm : {false, true}) {
      opt.time_warm_start = warm;
      HcodSolver solver(opt);
      const auto t0 = std::chrono::steady_clock::now();
      Status status = Status::Optimal;
      Eigen::VectorXd u;
      int iterations = 0;
      for (int rep = 0; rep < 3; ++rep) {  // repeated: the warm path after a capped solve
        EXPECT_NO_THROW({
          const Result& r = solver.solve(p);
          status = r.status;
          u = r.u;
          iterations = r.iterations;
        });
        EXPECT_EQ(status, Status::MaxIterations);
        EXPECT_LE(iterations, cap);
        EXPECT_EQ(u.size(), p.n);
        EXPECT_TRUE(u.allFinite());
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      EXPECT_LT(seconds, 1.0);
      // Raising the cap afterwards on the same solver gives the optimum.
      SolverOptions relaxed = opt;
      relaxed.max_iterations = 0;
      solver.setOptions(relaxed);
      const Result& r = solver.solve(p);
      EXPECT_EQ(r.status, Status::Optimal);
      EXPECT_LT(relativeDistance(r.u, reference.u), 1e-7);
    }
  }
}

TEST(HcodRobustness, TimeSplitIsMeasuredOnlyWhenAskedFor) {
  // SolverOptions::time_breakdown: the split of Result::timings (it reads the clock around every
  // update of the decomposition). Off, only the total; on, a split that adds up to it.
  const Problem p = manyIterationsProblem();
  for (bool warm : {false, true}) {
    SCOPED_TRACE(warm ? "time warm start" : "cold");
    SolverOptions plain;
    plain.time_warm_start = warm;
    SolverOptions split = plain;
    split.time_breakdown = true;
    HcodSolver without(plain), with(split);
    for (int repeat = 0; repeat < 2; ++repeat) {  // the second solve replays (warm)
      const Result& a = without.solve(p);
      ASSERT_EQ(a.status, Status::Optimal);
      EXPECT_GT(a.timings.total_us, 0.0);
      EXPECT_EQ(a.timings.decomposition_us, 0.0);
      EXPECT_EQ(a.timings.warm_start_us, 0.0);
      EXPECT_EQ(a.timings.active_search_us, 0.0);
      const Eigen::VectorXd u = a.u;
      const Result& b = with.solve(p);
      ASSERT_EQ(b.status, Status::Optimal);
      EXPECT_EQ(b.u, u) << "the split must not change the solve";
      EXPECT_GT(b.timings.decomposition_us, 0.0);
      if (warm && repeat == 1) {
        EXPECT_GT(b.timings.warm_start_us, 0.0);
      }
      EXPECT_GE(b.timings.active_search_us, 0.0);
      EXPECT_NEAR(b.timings.decomposition_us + b.timings.warm_start_us + b.timings.active_search_us,
                  b.timings.total_us, 1e-9 * (1.0 + b.timings.total_us));
    }
  }
}

TEST(HcodRobustness, DefaultCapNeverReachedOnHardProblems) {
  // Strongly degenerate, conflicting problems: the default cap is never hit and
  // no solve takes long.
  HcodSolver solver;
  int not_optimal = 0;
  std::string first;
  for (std::uint32_t seed = 0; seed < 100; ++seed) {
    std::mt19937 rng(seed);
    RandomHlspOptions o = randomLayout(rng, 10, 40, false, 6);
    o.activity = 1.0;
    o.conflict_noise = 1.0;
    o.bounds_level_vars = o.n;
    const Problem p = randomHlsp(o, rng);
    const Result& r = solver.solve(p);
    if (r.status != Status::Optimal && not_optimal++ == 0) first = "seed " + std::to_string(seed) + ": " + r.message;
  }
  EXPECT_EQ(not_optimal, 0) << first;
}

// ------------------------------------------------------------------ damping

Problem nearlyParallel(double eps) {
  // Two nearly parallel rows asking for slightly different things: the
  // undamped solution is ~ delta / eps along the second variable.
  Problem p;
  p.n = 3;
  p.levels.push_back(eq("pair", mat(2, 3, {1, 0, 0, 1, eps, 0}), vec({1.0, 1.001})));
  return p;
}

TEST(HcodRobustness, DampingIsFiniteAndSmoothNearSingularity) {
  SolverOptions damped_options;
  damped_options.damping = 0.05;
  HcodSolver damped(damped_options);
  HcodSolver plain;
  SvdRecursionSolver svd;
  Eigen::VectorXd previous_damped, previous_plain;
  double max_jump_damped = 0, max_jump_plain = 0;
  for (double eps : {1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5}) {
    SCOPED_TRACE("eps " + std::to_string(eps));
    const Problem p = nearlyParallel(eps);
    const Result& rd = damped.solve(p);
    ASSERT_EQ(rd.status, Status::Optimal);
    ASSERT_TRUE(rd.u.allFinite());
    const Eigen::VectorXd ud = rd.u;
    // Tikhonov on one level: u = (A^T A + mu^2 I)^{-1} A^T b.
    const Eigen::MatrixXd& A = p.levels[0].A;
    const Eigen::VectorXd tik = (A.transpose() * A + 0.05 * 0.05 * Eigen::MatrixXd::Identity(3, 3)).ldlt().solve(A.transpose() * p.levels[0].lb);
    EXPECT_LT((ud - tik).norm(), 1e-9 * (1 + tik.norm())) << ud.transpose() << " vs " << tik.transpose();
    EXPECT_LT(ud.norm(), 2.0);
    const Result& rp = plain.solve(p);
    ASSERT_EQ(rp.status, Status::Optimal);
    const Eigen::VectorXd up = rp.u;
    EXPECT_GT(up.norm(), 0.9 * 1e-3 / eps);  // undamped: 1e-3 / eps along u_1
    const Result& rs = svd.solve(p);
    EXPECT_LT(relativeDistance(up, rs.u), 1e-8);
    if (previous_damped.size()) {
      max_jump_damped = std::max(max_jump_damped, (ud - previous_damped).norm());
      max_jump_plain = std::max(max_jump_plain, (up - previous_plain).norm());
    }
    previous_damped = ud;
    previous_plain = up;
  }
  EXPECT_LT(max_jump_damped, 0.1);
  EXPECT_GT(max_jump_plain, 10.0);
}

TEST(HcodRobustness, DampingOnAStackStaysFiniteAndNearTheLowerLevels) {
  // Level 1 singular but for eps; damping keeps u small where the undamped
  // solution shoots off (~0.1 / eps).
  for (double eps : {1e-4, 1e-6, 1e-8}) {
    Problem p;
    p.n = 3;
    p.levels.push_back(eq("first", mat(1, 3, {0, 0, 1}), vec({0.3})));
    p.levels.push_back(eq("second", mat(2, 3, {1, 0, 0, 1, eps, 0}), vec({0.5, 0.6})));
    p.levels.push_back(level("ineq", mat(1, 3, {1, 1, 1}), vec({-kInf}), vec({10.0})));
    SolverOptions o;
    o.damping = 0.1;
    HcodSolver damped(o);
    const Result& r = damped.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << eps;
    EXPECT_TRUE(r.u.allFinite());
    // Level 0 is damped too (min (u2 - 0.3)^2 + mu^2 u2^2), independently of level 1's columns.
    EXPECT_NEAR(r.u[2], 0.3 / (1 + 0.1 * 0.1), 1e-9);
    EXPECT_LT(r.u.norm(), 5.0) << r.u.transpose();
  }
}

TEST(HcodRobustness, ZeroDampingMatchesUndampedReferences) {
  SolverOptions zero;
  zero.damping = 0.0;
  HcodSolver hcod(zero);
  CascadeSolver cascade;
  SvdRecursionSolver svd;
  int checked = 0;
  for (std::uint32_t seed = 0; seed < 60; ++seed) {
    std::mt19937 rng(seed);
    RandomHlspOptions o = randomLayout(rng, 4, 25, seed % 2 == 0, 5);
    const Problem p = randomHlsp(o, rng);
    const Result r = hcod.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << seed;
    const Result ref = seed % 2 == 0 ? svd.solve(p) : cascade.solve(p);
    ASSERT_EQ(ref.status, Status::Optimal) << seed;
    EXPECT_TRUE(compareViolations(p, r.w, ref.w).agree) << seed;
    EXPECT_LT(relativeDistance(r.u, ref.u), 1e-7) << seed;
    ++checked;
  }
  EXPECT_EQ(checked, 60);
}

// Options a solver cannot use are refused by every solver's constructor, with the parameter
// named (a negative damping was taken as none and lost the equality fast path; a negative cap
// meant the default; a NaN tolerance made every comparison false).
TEST(HcodRobustness, UnusableOptionsAreRefusedByEverySolver) {
  auto message = [](const SolverOptions& o, const std::string& method) {
    try {
      makeSolver(method, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  SolverOptions negative_damping;
  negative_damping.damping = -0.1;
  SolverOptions nan_tolerance;
  nan_tolerance.feasibility_tolerance = std::nan("");
  SolverOptions negative_cap;
  negative_cap.max_iterations = -1;
  SolverOptions inf_threshold;
  inf_threshold.rank_threshold = std::numeric_limits<double>::infinity();
  SolverOptions negative_multiplier_tolerance;
  negative_multiplier_tolerance.multiplier_tolerance = -1e-9;
  for (const char* method : {"hcod", "svd", "cod", "cascade"}) {
    EXPECT_EQ(message(negative_damping, method), "SolverOptions::damping must be finite and >= 0, got -0.1") << method;
    EXPECT_EQ(message(nan_tolerance, method), "SolverOptions::feasibility_tolerance must be finite and >= 0, got nan") << method;
    EXPECT_EQ(message(negative_cap, method), "SolverOptions::max_iterations must be >= 0 (0: the default cap), got -1") << method;
    EXPECT_NE(message(inf_threshold, method).find("rank_threshold"), std::string::npos) << method;
    EXPECT_NE(message(negative_multiplier_tolerance, method).find("multiplier_tolerance"), std::string::npos) << method;
    EXPECT_EQ(message(SolverOptions{}, method), "accepted") << method;
  }
  // setOptions keeps the solver's options when the new ones are refused.
  HcodSolver hcod;
  EXPECT_THROW(hcod.setOptions(negative_damping), std::invalid_argument);
  EXPECT_EQ(hcod.options().damping, 0.0);
  SolverOptions zero_tolerances;  // zeros are usable: exact comparisons
  zero_tolerances.feasibility_tolerance = 0;
  zero_tolerances.multiplier_tolerance = 0;
  zero_tolerances.rank_threshold = 0;
  EXPECT_NO_THROW(hcod.setOptions(zero_tolerances));
}

// ----------------------------------------------------- infeasible top level

TEST(HcodRobustness, InfeasibleHighestLevelDegradesToLeastViolation) {
  Problem p;
  p.n = 3;
  // Level 0: x0 >= 1 and x0 <= 0.
  p.levels.push_back(level("contradiction", mat(2, 3, {1, 0, 0, 1, 0, 0}), vec({1.0, -kInf}), vec({kInf, 0.0})));
  // Level 1: x1 = 2 and x0 + x2 = 1 (the second must use x2, x0 is frozen).
  p.levels.push_back(eq("task", mat(2, 3, {0, 1, 0, 1, 0, 1}), vec({2.0, 1.0})));
  // Level 2: x0 = 3 (no freedom left for it).
  p.levels.push_back(eq("wish", mat(1, 3, {1, 0, 0}), vec({3.0})));
  for (bool warm : {false, true}) {
    SolverOptions o;
    o.time_warm_start = warm;
    HcodSolver solver(o);
    for (int rep = 0; rep < 2; ++rep) {
      const Result& r = solver.solve(p);
      ASSERT_EQ(r.status, Status::Optimal) << r.message;
      EXPECT_NEAR(r.u[0], 0.5, 1e-12);
      EXPECT_NEAR(r.u[1], 2.0, 1e-12);
      EXPECT_NEAR(r.u[2], 0.5, 1e-12);
      EXPECT_NEAR(r.w[0][0], -0.5, 1e-12);
      EXPECT_NEAR(r.w[0][1], 0.5, 1e-12);
      EXPECT_NEAR(r.w[1].norm(), 0.0, 1e-12);
      EXPECT_NEAR(r.w[2][0], -2.5, 1e-12);
      std::string summary;
      EXPECT_TRUE(kktMinimumNorm(p, r.u, &summary)) << summary;
      // Both contradictory rows are held (the violated side of each).
      ASSERT_EQ(r.active[0].size(), 2u);
    }
  }
}

TEST(HcodRobustness, InfeasibleEqualitiesAndInequalitiesAtTheTop) {
  // Conflicting equalities x0 = 1, x0 = 0 and a contradictory pair on x0 + x1.
  Problem p;
  p.n = 4;
  p.levels.push_back(level("top", mat(4, 4, {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0}),
                           vec({1.0, 0.0, 2.0, -kInf}), vec({1.0, 0.0, kInf, 1.0})));
  p.levels.push_back(eq("rest", mat(2, 4, {0, 0, 1, 0, 0, 0, 0, 1}), vec({-1.0, 4.0})));
  HcodSolver solver;
  const Result& r = solver.solve(p);
  ASSERT_EQ(r.status, Status::Optimal) << r.message;
  // Least squares of (x0-1, x0, x0+x1-2, x0+x1-1): x0 = 0.5, x0 + x1 = 1.5.
  EXPECT_NEAR(r.u[0], 0.5, 1e-10);
  EXPECT_NEAR(r.u[1], 1.0, 1e-10);
  EXPECT_NEAR(r.u[2], -1.0, 1e-10);
  EXPECT_NEAR(r.u[3], 4.0, 1e-10);
  std::string summary;
  EXPECT_TRUE(kktMinimumNorm(p, r.u, &summary)) << summary;
}

TEST(HcodRobustness, DuplicatedHigherLevelRowsActivatedByALowerLevel) {
  // Found by test_hcod_random (DuplicatedRows, small seed 141016): level 0
  // holds two rows twice and four times (n = 3); level 1 pushes on them, so
  // more dependent copies of level 0's rows become active in level 1's pre
  // block than its preallocated capacity (min(n, rows) = 3). The rebuild then
  // writes past the block's W (Eigen bounds assertion in
  // decomposition.cpp factorize; heap corruption in Release, seen as
  // "free(): invalid next size" later in the process).
  const Eigen::RowVector3d a(0.72611288838644739, 0.68325826997060235, 0.076929902091906574);
  const Eigen::RowVector3d b(0.7664030340788538, 0.63515794903489164, -0.095920639762863857);
  Problem p;
  p.n = 3;
  Level top("top", 3);
  top.addRow(a, 1.8866452438157792, 1.8866452438157792);
  top.addRow(b, 0.70276865432673286, 1.2415631415809385);
  top.addRow(a, 1.8866452438157792, 1.8866452438157792);
  for (int c = 0; c < 3; ++c) top.addRow(b, 0.70276865432673286, 1.2415631415809385);
  Level low("low", 3);
  low.addRow(Eigen::RowVector3d(-0.016556719383693554, -0.34308640466060514, -0.93915791748795319), -1.4449419764147149,
             -1.4449419764147149);
  low.addRow(Eigen::RowVector3d(0.31382820393000088, 0.5557784998907882, 0.76981953565573735), -kInf, 1.4672715901538183);
  p.levels = {top, low};
  CascadeSolver cascade;
  const Result ref = cascade.solve(p);
  ASSERT_EQ(ref.status, Status::Optimal);
  // Solved in a child process (a heap corruption must fail this test, not
  // abort the whole binary): exit code 0 when every solve is right.
  auto solveAll = [&]() -> int {
    for (bool warm : {false, true}) {
      SolverOptions o;
      o.time_warm_start = warm;
      HcodSolver solver(o);
      for (int rep = 0; rep < 3; ++rep) {
        const Result& r = solver.solve(p);
        if (r.status != Status::Optimal) return 2;
        if (!compareViolations(p, r.w, ref.w).agree) return 3;
        if (relativeDistance(r.u, ref.u) > 1e-7) return 4;
        if (!kktMinimumNorm(p, r.u)) return 5;
      }
    }
    return 0;
  };
  EXPECT_EXIT(std::_Exit(solveAll()), ::testing::ExitedWithCode(0), "")
      << "exit 2: not Optimal, 3: violations differ from the cascade, 4: x differs, 5: KKT fails; a signal: crash";
}

// ------------------------------------------------------------- minimum norm

TEST(HcodRobustness, MinimumNormWhenTheOptimumIsNotUnique) {
  HcodSolver solver;
  {  // an underdetermined equality
    Problem p;
    p.n = 3;
    p.levels.push_back(eq("sum", mat(1, 3, {1, 1, 0}), vec({2.0})));
    const Result& r = solver.solve(p);
    ASSERT_EQ(r.status, Status::Optimal);
    EXPECT_LT((r.u - vec({1, 1, 0})).norm(), 1e-12) << r.u.transpose();
  }
  {  // an active inequality and a compatible equality
    Problem p;
    p.n = 3;
    p.levels.push_back(level("half-space", mat(1, 3, {1, 1, 1}), vec({3.0}), vec({kInf})));
    p.levels.push_back(eq("tie", mat(1, 3, {1, -1, 0}), vec({0.0})));
    const Result& r = solver.solve(p);
    ASSERT_EQ(r.status, Status::Optimal);
    EXPECT_LT((r.u - vec({1, 1, 1})).norm(), 1e-12) << r.u.transpose();
  }
  {  // only inactive inequalities: the optimum set is a box, its min-norm point 0 ...
    Problem p;
    p.n = 2;
    p.levels.push_back(level("box", Eigen::MatrixXd::Identity(2, 2), vec({-1, -1}), vec({1, 1})));
    const Result& r = solver.solve(p);
    ASSERT_EQ(r.status, Status::Optimal);
    EXPECT_LT(r.u.norm(), 1e-14);
  }
  {  // ... unless the box excludes 0: its nearest point
    Problem p;
    p.n = 2;
    p.levels.push_back(level("box", Eigen::MatrixXd::Identity(2, 2), vec({0.5, -1}), vec({1, -0.25})));
    p.levels.push_back(level("loose", mat(1, 2, {1, 1}), vec({-5.0}), vec({5.0})));
    const Result& r = solver.solve(p);
    ASSERT_EQ(r.status, Status::Optimal);
    EXPECT_LT((r.u - vec({0.5, -0.25})).norm(), 1e-12) << r.u.transpose();
  }
  {  // a violated level whose least-violation set is a segment
    Problem p;
    p.n = 2;
    p.levels.push_back(level("apart", mat(2, 2, {1, 1, 1, 1}), vec({4.0, -kInf}), vec({kInf, 2.0})));
    const Result& r = solver.solve(p);
    ASSERT_EQ(r.status, Status::Optimal);
    EXPECT_LT((r.u - vec({1.5, 1.5})).norm(), 1e-12) << r.u.transpose();
  }
  // Random rank-deficient problems: certified minimum norm.
  int failures = 0;
  std::string first;
  for (std::uint32_t seed = 0; seed < 100; ++seed) {
    std::mt19937 rng(seed);
    RandomHlspOptions o;
    o.n = 12;
    o.levels = {{3, 2, 0}, {4, 1, 2}, {3, 1, 1}};  // far from full rank: large free space
    o.inequality_fraction = 0.5;
    const Problem p = randomHlsp(o, rng);
    const Result& r = solver.solve(p);
    std::string summary;
    if ((r.status != Status::Optimal || !kktMinimumNorm(p, r.u, &summary)) && failures++ == 0)
      first = "seed " + std::to_string(seed) + ": " + summary;
  }
  EXPECT_EQ(failures, 0) << first;
}

// ------------------------------------------------------------ empty levels

TEST(HcodRobustness, LevelsWithZeroRows) {
  const Problem base = validProblem();
  HcodSolver solver;
  const Result reference = solver.solve(base);
  ASSERT_EQ(reference.status, Status::Optimal);
  for (int where = 0; where <= 3; ++where) {
    for (int count : {1, 2}) {
      SCOPED_TRACE("empty levels at " + std::to_string(where) + " x" + std::to_string(count));
      Problem p = base;
      for (int c = 0; c < count; ++c) p.levels.insert(p.levels.begin() + where, Level("empty", p.n));
      for (bool warm : {false, true}) {
        SolverOptions o;
        o.time_warm_start = warm;
        HcodSolver s(o);
        for (int rep = 0; rep < 2; ++rep) {
          const Result& r = s.solve(p);
          ASSERT_EQ(r.status, Status::Optimal) << r.message;
          EXPECT_LT(relativeDistance(r.u, reference.u), 1e-12);
          ASSERT_EQ(r.w.size(), p.levels.size());
          ASSERT_EQ(r.active.size(), p.levels.size());
          for (int c = 0; c < count; ++c) {
            EXPECT_EQ(r.w[where + c].size(), 0);
            EXPECT_TRUE(r.active[where + c].empty());
          }
          ASSERT_EQ(r.lambda.size(), p.levels.size());
          int rows = 0;
          for (std::size_t k = 0; k < p.levels.size(); ++k) {
            rows += p.levels[k].rows();
            EXPECT_EQ(r.lambda[k].size(), rows) << "level " << k;
          }
        }
      }
    }
  }
  // Only empty levels.
  Problem empty;
  empty.n = 3;
  empty.levels.push_back(Level("a", 3));
  empty.levels.push_back(Level("b", 3));
  const Result& r = solver.solve(empty);
  EXPECT_EQ(r.status, Status::Optimal);
  EXPECT_LT(r.u.norm(), 1e-15);
  EXPECT_EQ(r.u.size(), 3);
}

// ------------------------------------------------------ rows added, removed

TEST(HcodRobustness, RowsAddedAndRemovedBetweenSolves) {
  // A "collision" level whose rows come into range and leave again, with and
  // without row ids, on one solver that is never reset; every solve compared
  // to a fresh cold solve and certified.
  for (bool with_ids : {true, false}) {
    SCOPED_TRACE(with_ids ? "row ids" : "no row ids");
    std::mt19937 rng(with_ids ? 11 : 12);
    RandomHlspOptions o;
    o.n = 20;
    o.bounds_level_vars = 20;
    o.levels = {{6, 6, 0, 0.0}, {4, 3, 1, 0.0}, {20, 20, 0, 0.0}};
    o.conflict_noise = 0.2;
    Problem p = randomHlsp(o, rng);
    // The collision level, inserted at level 1, empty to begin with.
    p.levels.insert(p.levels.begin() + 1, Level("collisions", p.n));
    HcodSolver warm;
    std::int64_t next_id = 100;
    int solves = 0, failures = 0, max_rows = 0;
    std::string first;
    std::uniform_real_distribution<double> U(-1, 1);
    for (int step = 0; step < 200; ++step) {
      Level& C = p.levels[1];
      const int action = std::uniform_int_distribution<int>(0, 2)(rng);
      if (action != 0 || C.rows() == 0) {  // a pair comes into range: one-sided row cutting the current optimum
        Eigen::RowVectorXd a(p.n);
        for (int j = 0; j < p.n; ++j) a[j] = U(rng);
        a.normalize();
        const double bound = std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
        if (with_ids) C.addRow(a, -kInf, bound, next_id++);
        else C.addRow(a, -kInf, bound);
      }
      if (action == 0 && C.rows() > 0) {  // one leaves
        C.removeRow(std::uniform_int_distribution<int>(0, C.rows() - 1)(rng));
      }
      if (C.rows() > 12) C.removeRow(0);
      max_rows = std::max(max_rows, C.rows());
      // The tasks move a little.
      for (int i = 0; i < p.levels[2].rows(); ++i) p.levels[2].lb[i] = p.levels[2].ub[i] = p.levels[2].lb[i] + 0.01 * U(rng);
      const Result& rw = warm.solve(p);
      SolverOptions cold_options;
      cold_options.time_warm_start = false;
      HcodSolver cold(cold_options);
      const Result& rc = cold.solve(p);
      ++solves;
      std::string why;
      if (rw.status != Status::Optimal) why = std::string("warm status ") + toString(rw.status);
      else if (rc.status != Status::Optimal) why = std::string("cold status ") + toString(rc.status);
      else if (!compareViolations(p, rw.w, rc.w).agree) why = compareViolations(p, rw.w, rc.w).message;
      else if (relativeDistance(rw.u, rc.u) > 1e-7) why = "x differs from the cold solve";
      else if (std::string s; !kktMinimumNorm(p, rw.u, &s)) why = "KKT: " + s;
      if (!why.empty() && failures++ == 0) first = "step " + std::to_string(step) + ": " + why;
    }
    EXPECT_EQ(solves, 200);
    EXPECT_GE(max_rows, 8);
    EXPECT_EQ(failures, 0) << first;
  }
}

// --------------------------------------------------------------- active set

/// Checks the reported active set against the rows at their bounds at u.
std::string checkActiveSet(const Problem& p, const Result& r) {
  const double tol = 1e-7;
  std::ostringstream err;
  if (r.active.size() != p.levels.size()) return "active has the wrong number of levels";
  for (std::size_t k = 0; k < p.levels.size(); ++k) {
    const Level& L = p.levels[k];
    std::vector<int> reported(L.rows(), 0);
    for (const ActiveRow& a : r.active[k]) {
      if (a.row < 0 || a.row >= L.rows()) return "row index out of range";
      if (reported[a.row]++) err << "level " << k << " row " << a.row << " reported twice; ";
      const double v = L.A.row(a.row).dot(r.u);
      const double scale = 1 + std::max(std::isfinite(L.lb[a.row]) ? std::abs(L.lb[a.row]) : 0.0,
                                        std::isfinite(L.ub[a.row]) ? std::abs(L.ub[a.row]) : 0.0);
      if (L.isEquality(a.row)) {
        if (a.side != BoundSide::Equality) err << "level " << k << " row " << a.row << ": equality reported with a side; ";
      } else if (a.side == BoundSide::Upper) {
        // At the upper bound, or violated beyond it (held, frozen).
        if (!(v >= L.ub[a.row] - tol * scale)) err << "level " << k << " row " << a.row << ": reported Upper, a u - ub = " << v - L.ub[a.row] << "; ";
      } else if (a.side == BoundSide::Lower) {
        if (!(v <= L.lb[a.row] + tol * scale)) err << "level " << k << " row " << a.row << ": reported Lower, a u - lb = " << v - L.lb[a.row] << "; ";
      } else {
        err << "level " << k << " row " << a.row << ": inequality reported as Equality; ";
      }
    }
    for (int i = 0; i < L.rows(); ++i) {
      if (reported[i]) continue;
      const double v = L.A.row(i).dot(r.u);
      const double scale = 1 + std::max(std::isfinite(L.lb[i]) ? std::abs(L.lb[i]) : 0.0,
                                        std::isfinite(L.ub[i]) ? std::abs(L.ub[i]) : 0.0);
      if (L.isEquality(i)) err << "level " << k << " row " << i << ": equality not reported; ";
      else if (v > L.ub[i] + tol * scale || v < L.lb[i] - tol * scale)
        err << "level " << k << " row " << i << ": violated (w = " << r.w[k][i] << ") but not reported; ";
    }
  }
  return err.str();
}

TEST(HcodRobustness, ActiveSetReportingMatchesRowsAtBounds) {
  HcodSolver solver;
  int failures = 0, reported_inequalities = 0, upper = 0, lower = 0;
  std::string first;
  for (std::uint32_t seed = 0; seed < 150; ++seed) {
    std::mt19937 rng(seed);
    RandomHlspOptions o = randomLayout(rng, 4, 30, false, 5);
    o.two_sided_fraction = 0.5;
    o.activity = 0.7;
    o.bounds_level_vars = seed % 2 ? o.n : 0;
    const Problem p = randomHlsp(o, rng);
    const Result& r = solver.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << seed;
    const std::string why = checkActiveSet(p, r);
    if (!why.empty() && failures++ == 0) first = "seed " + std::to_string(seed) + ": " + why;
    for (const auto& lv : r.active)
      for (const ActiveRow& a : lv) {
        upper += a.side == BoundSide::Upper;
        lower += a.side == BoundSide::Lower;
        reported_inequalities += a.side != BoundSide::Equality;
      }
  }
  EXPECT_EQ(failures, 0) << first;
  EXPECT_GT(upper, 50);
  EXPECT_GT(lower, 50);
}

TEST(HcodRobustness, ActiveSetOfAKnownProblem) {
  Problem p;
  p.n = 2;
  p.levels.push_back(level("box", Eigen::MatrixXd::Identity(2, 2), vec({-1, -1}), vec({1, 1})));
  p.levels.push_back(eq("far", Eigen::MatrixXd::Identity(2, 2), vec({3, -0.5})));
  HcodSolver solver;
  const Result& r = solver.solve(p);
  ASSERT_EQ(r.status, Status::Optimal);
  EXPECT_LT((r.u - vec({1, -0.5})).norm(), 1e-12);
  ASSERT_EQ(r.active[0].size(), 1u);
  EXPECT_EQ(r.active[0][0].row, 0);
  EXPECT_EQ(r.active[0][0].side, BoundSide::Upper);
  ASSERT_EQ(r.active[1].size(), 2u);
  for (const ActiveRow& a : r.active[1]) EXPECT_EQ(a.side, BoundSide::Equality);
  // Mirrored: the lower side.
  p.levels[1].lb[0] = p.levels[1].ub[0] = -3;
  const Result& r2 = solver.solve(p);
  ASSERT_EQ(r2.active[0].size(), 1u);
  EXPECT_EQ(r2.active[0][0].row, 0);
  EXPECT_EQ(r2.active[0][0].side, BoundSide::Lower);
}

// ------------------------------------------------------------- multipliers

/// Stationarity and signs of Result::lambda (result.hpp's convention).
/// Signs, lexicographically (IJRR 2014, the release rule of the solver): a row
/// of level j held at a bound must have a multiplier of the right sign at the
/// first level i > j that uses it (the first nonzero lambda[i] on it: lower
/// levels' multipliers on it are zero until then). A row that an intermediate
/// level needs (nonzero multiplier) is, for every level below, as good as an
/// equality (any level-i optimum keeps it active), so those levels may give it
/// either sign. Inactive rows have exactly 0 at every level.
std::string checkMultipliers(const Problem& p, const Result& r, int* strict_sign_violations = nullptr) {
  std::ostringstream err;
  if (r.lambda.size() != p.levels.size()) return "lambda has the wrong number of levels";
  int offset = 0;
  std::vector<int> level_offset;
  for (const Level& L : p.levels) { level_offset.push_back(offset); offset += L.rows(); }
  for (std::size_t k = 0; k < p.levels.size(); ++k) {
    const int rows = level_offset[k] + p.levels[k].rows();
    if (r.lambda[k].size() != rows) return "lambda[" + std::to_string(k) + "] has the wrong size";
    if (!r.lambda[k].allFinite()) return "lambda[" + std::to_string(k) + "] not finite";
  }
  for (std::size_t k = 0; k < p.levels.size(); ++k) {
    const Eigen::VectorXd& lam = r.lambda[k];
    // Own rows: lambda = w.
    const Eigen::VectorXd own = lam.segment(level_offset[k], p.levels[k].rows());
    if ((own - r.w[k]).norm() > 1e-9 * (1 + r.w[k].norm())) err << "level " << k << ": own multipliers != w; ";
    Eigen::VectorXd g = p.levels[k].A.transpose() * r.w[k];
    const double scale = 1 + g.norm() + lam.norm();
    for (std::size_t j = 0; j < k; ++j) {
      const Level& L = p.levels[j];
      const Eigen::VectorXd lj = lam.segment(level_offset[j], L.rows());
      g += L.A.transpose() * lj;
      std::vector<BoundSide> side(L.rows());
      std::vector<bool> held(L.rows(), false);
      for (const ActiveRow& a : r.active[j]) { held[a.row] = true; side[a.row] = a.side; }
      for (int i = 0; i < L.rows(); ++i) {
        const double l = lj[i];
        const double v = L.A.row(i).dot(r.u);
        const bool violated = v > L.ub[i] + 1e-7 * (1 + std::abs(L.ub[i])) || v < L.lb[i] - 1e-7 * (1 + std::abs(L.lb[i]));
        if (!held[i]) {
          if (l != 0.0) err << "level " << k << ": inactive row " << i << " of level " << j << " has lambda " << l << "; ";
          continue;
        }
        if (L.isEquality(i) || violated) continue;  // any sign (frozen)
        const bool wrong = (side[i] == BoundSide::Upper && l < -1e-7 * scale) || (side[i] == BoundSide::Lower && l > 1e-7 * scale);
        if (!wrong) continue;
        if (strict_sign_violations) ++*strict_sign_violations;
        bool needed_between = false;
        for (std::size_t m = j + 1; m < k; ++m)
          needed_between = needed_between || std::abs(r.lambda[m][level_offset[j] + i]) > 1e-9 * (1 + r.lambda[m].norm());
        if (!needed_between)
          err << "level " << k << ": row " << i << " of level " << j << " held at its "
              << (side[i] == BoundSide::Upper ? "upper" : "lower") << " bound has lambda " << l
              << " of the wrong sign, and no level in between uses it; ";
      }
    }
    if (g.norm() > 1e-8 * scale) err << "level " << k << ": stationarity residual " << g.norm() << "; ";
  }
  return err.str();
}

/// What differs between r and the SVD recursion's solution of p (an equality
/// stack): the violations level by level, and u (both minimum-norm); empty when
/// they agree. The SVD recursion must solve p.
std::string differencesFromSvdRecursion(const Problem& p, const Result& r, SvdRecursionSolver& svd) {
  const Result ref = svd.solve(p);
  if (ref.status != Status::Optimal) return "the SVD recursion did not solve it; ";
  std::string why;
  const ViolationComparison cmp = compareViolations(p, r.w, ref.w);
  if (!cmp.agree) why += "violations differ from the SVD recursion: " + cmp.message;
  if ((r.u - ref.u).norm() > 1e-7 * (1 + ref.u.norm())) why += "u differs from the SVD recursion; ";
  return why;
}

TEST(HcodRobustness, MultipliersSatisfyStationarityWithCorrectSigns) {
  HcodSolver cold(SolverOptions{});
  int failures = 0, checked_levels = 0, nonzero_upper = 0, nonzero_lower = 0, strict_sign_violations = 0;
  std::string first;
  for (std::uint32_t seed = 0; seed < 150; ++seed) {
    std::mt19937 rng(seed);
    RandomHlspOptions o = randomLayout(rng, 4, 30, seed % 6 == 0, 5);
    o.two_sided_fraction = 0.5;
    o.activity = 0.7;
    o.bounds_level_vars = seed % 2 ? o.n : 0;
    const Problem p = randomHlsp(o, rng);
    cold.reset();
    const Result& r = cold.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << seed;
    const std::string why = checkMultipliers(p, r, &strict_sign_violations);
    if (!why.empty() && failures++ == 0) first = "seed " + std::to_string(seed) + ": " + why;
    checked_levels += static_cast<int>(p.levels.size());
    int offset = 0;
    for (std::size_t j = 0; j + 1 < p.levels.size(); ++j) {
      for (const ActiveRow& a : r.active[j]) {
        const double l = r.lambda.back()[offset + a.row];
        nonzero_upper += a.side == BoundSide::Upper && l > 1e-6;
        nonzero_lower += a.side == BoundSide::Lower && l < -1e-6;
      }
      offset += p.levels[j].rows();
    }
  }
  EXPECT_EQ(failures, 0) << first;
  EXPECT_GT(checked_levels, 300);
  EXPECT_GT(nonzero_upper, 5);  // the signs were really exercised
  EXPECT_GT(nonzero_lower, 5);
  // Reported for the lead: how often the per-level sign convention of
  // result.hpp (without the lexicographic exception) does not hold.
  std::printf("multipliers with the per-level sign convention violated (lexicographically allowed): %d\n",
              strict_sign_violations);
}

TEST(HcodRobustness, TimeWarmStartedMultipliersSatisfyStationarityWithCorrectSigns) {
  // Along trajectories the time warm start certifies the replayed active set, or
  // goes on searching from the replayed blocks, or resumes after a certified
  // prefix: whichever path, the multipliers at the final point must hold.
  int failures = 0, steps = 0, replay_steps = 0;
  std::string first;
  for (std::uint32_t seed = 0; seed < 6; ++seed) {
    RandomTrajectoryOptions t;
    t.problem.n = 20 + 4 * static_cast<int>(seed);
    t.problem.bounds_level_vars = seed % 2 ? t.problem.n : 0;
    t.problem.levels = {{6, 5, 0, 0.6}, {4, 3, 1, 0.5}, {8, 5, 2, 0.6}, {6, 4, 2, 0.0}};
    t.problem.two_sided_fraction = 0.4;
    t.problem.activity = 0.6;
    t.steps = 120;
    t.drift = 0.6;
    t.toggle_probability = seed % 3 == 0 ? 0.02 : 0.0;  // rows that come and go
    const std::vector<Problem> traj = randomTrajectory(t, std::uint32_t{900 + seed});
    HcodSolver warm;  // time warm start and multipliers on by default
    for (std::size_t s = 0; s < traj.size(); ++s) {
      const Result& r = warm.solve(traj[s]);
      ASSERT_EQ(r.status, Status::Optimal) << "seed " << seed << " step " << s << ": " << r.message;
      ++steps;
      replay_steps += r.iterations == 1;
      const std::string why = checkMultipliers(traj[s], r);
      if (!why.empty() && failures++ == 0) first = "seed " + std::to_string(seed) + " step " + std::to_string(s) + ": " + why;
    }
  }
  EXPECT_EQ(failures, 0) << failures << " of " << steps << " steps; first: " << first;
  EXPECT_GT(replay_steps, steps / 10) << "the replay must be exercised";
  EXPECT_GT(steps - replay_steps, steps / 20) << "and the searches after a failed certificate";
  std::printf("time-warm multipliers: %d steps, %d certified by the replay, %d failures\n", steps, replay_steps, failures);
}

TEST(HcodRobustness, ImplicitBasisReplayCertifiesTaskStacksLikeTheSearch) {
  // The replay on an implicit basis (implicit_replay*.cpp) certifies the
  // remembered set of tasks over joint-limit bounds and inequalities, then a
  // velocity level c u = t (scaled identity) or nothing (the minimum-norm
  // stage): sets whose rows are all exact (seeds 0-7), and sets with
  // conflicts — rows dependent on higher levels, noisy targets (seeds 8-15:
  // N rows, non-zero slacks and multipliers above the last level). Its
  // answers must be the cold search's, with multipliers that hold, and it
  // must be the path most steps take.
  int steps = 0, implicit = 0, implicit_with_conflicts = 0, failures = 0;
  int outcome[4] = {0, 0, 0, 0};  // by WarmStart
  std::string first;
  for (std::uint32_t seed = 0; seed < 16; ++seed) {
    const bool velocity = seed % 2 == 0;
    const bool conflicts = seed >= 8;
    RandomTrajectoryOptions t;
    t.problem.n = 30 + 2 * static_cast<int>(seed % 8);
    t.problem.bounds_level_vars = t.problem.n - 10;
    t.problem.levels = {{8, 8, 0, 1.0}, {3, 3, 0, 0.0}, {6, 6, 0, 0.0}, {3, 3, 0, 0.3}};
    if (conflicts) t.problem.levels = {{8, 6, 0, 1.0}, {3, 3, 0, 0.0}, {6, 4, 2, 0.0}, {4, 2, 2, 0.3}};
    t.problem.two_sided_fraction = 0.3;
    t.problem.activity = 0.4;
    t.problem.conflict_noise = conflicts ? 0.2 : 0.0;
    t.steps = 150;
    t.drift = 0.4;
    std::vector<Problem> traj = randomTrajectory(t, std::uint32_t{1700 + seed});
    for (Problem& p : traj) {
      if (!velocity) continue;
      Level v;
      v.name = "velocity";
      v.A = 0.5 * Eigen::MatrixXd::Identity(p.n, p.n);
      v.lb = v.ub = Eigen::VectorXd::Constant(p.n, 0.1 * static_cast<double>(seed));
      p.levels.push_back(v);
    }
    HcodSolver warm;
    SolverOptions cold_options;
    cold_options.time_warm_start = false;
    HcodSolver cold(cold_options);
    for (std::size_t s = 0; s < traj.size(); ++s) {
      const Result& rw = warm.solve(traj[s]);
      ASSERT_EQ(rw.status, Status::Optimal) << "seed " << seed << " step " << s << ": " << rw.message;
      ++steps;
      implicit += rw.warm_start == WarmStart::CertifiedImplicit;
      implicit_with_conflicts += conflicts && rw.warm_start == WarmStart::CertifiedImplicit;
      outcome[static_cast<int>(rw.warm_start)]++;
      std::string why = checkMultipliers(traj[s], rw);
      const Eigen::VectorXd u = rw.u;
      const std::vector<Eigen::VectorXd> w = rw.w;
      const Result& rc = cold.solve(traj[s]);
      ASSERT_EQ(rc.status, Status::Optimal);
      const ViolationComparison cmp = compareViolations(traj[s], w, rc.w);
      if (!cmp.agree) why += " violations differ from the cold solve: " + cmp.message;
      if ((u - rc.u).norm() > 1e-7 * (1 + u.norm())) why += " u differs from the cold solve";
      if (!why.empty() && failures++ == 0)
        first = "seed " + std::to_string(seed) + " step " + std::to_string(s) + ": " + why;
    }
  }
  EXPECT_EQ(failures, 0) << failures << " of " << steps << " steps; first: " << first;
  EXPECT_GT(implicit, steps / 2) << "the implicit replay must certify most steps of these stacks";
  // Every active set of seeds 8-15 holds N rows: certified in priority order.
  EXPECT_GT(implicit_with_conflicts, steps / 4) << "and most of those with conflicts";
  std::printf("implicit-basis replay: %d of %d steps certified (%d with conflicts; explicit HCOD %d, searched %d, cold %d), %d failures\n",
              implicit, steps, implicit_with_conflicts, outcome[static_cast<int>(WarmStart::CertifiedExplicit)],
              outcome[static_cast<int>(WarmStart::Searched)], outcome[static_cast<int>(WarmStart::Cold)], failures);
}

TEST(HcodRobustness, EqualityStackMultipliersWithDependentAndConflictingRows) {
  // The equality-only fast path folds a level's dependent rows into its L rows
  // by reflections from the left and gives lambda from those reflections: stacks
  // whose levels repeat their own and higher rows with other targets (so that
  // every level has N rows and conflicts), against stationarity, the SVD
  // recursion's violations and u.
  HcodSolver hcod;
  SvdRecursionSolver svd;
  int failures = 0, dependent_levels = 0;
  std::string first;
  for (std::uint32_t seed = 0; seed < 60; ++seed) {
    std::mt19937 rng(500 + seed);
    RandomHlspOptions o;
    o.n = 8 + static_cast<int>(seed % 25);
    o.equality_only = true;
    o.conflict_noise = 0.3;
    const int levels = 2 + static_cast<int>(seed % 4);
    for (int k = 0; k < levels; ++k) {
      RandomLevelSpec s;
      s.rows = 2 + static_cast<int>((seed + k) % 7);
      s.rank_free = std::max(1, s.rows - 2);
      s.rank_linked = k == 0 ? 0 : 1;
      o.levels.push_back(s);
    }
    Problem p = randomHlsp(o, rng);
    std::normal_distribution<double> shift(0.0, 1.0);
    for (int k = 0; k < levels; ++k) {
      Level& L = p.levels[k];
      const Eigen::RowVectorXd own = L.A.row(0);
      const double t = L.lb[0] + shift(rng);
      L.addRow(own, t, t);  // a repeated row of the level, another target
      if (k > 0) {
        const Eigen::RowVectorXd higher = 2.0 * p.levels[k - 1].A.row(0);
        const double th = shift(rng);
        L.addRow(higher, th, th);  // a higher level's row: no free column left for it
      }
      ++dependent_levels;
    }
    const Result& r = hcod.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << seed;
    const std::string why = checkMultipliers(p, r) + differencesFromSvdRecursion(p, r, svd);
    if (!why.empty() && failures++ == 0) first = "seed " + std::to_string(seed) + ": " + why;
  }
  EXPECT_EQ(failures, 0) << first;
  EXPECT_GE(dependent_levels, 150);
}

TEST(HcodRobustness, EqualityStackWhoseLastLevelTakesEveryFreeColumn) {
  // A last level with at least as many rows as free columns is solved by a QR
  // of its coordinates from the left (equality_fast_path.cpp, lastLevelByLeftQr),
  // kept only when its pivots are clearly above the rank threshold: stacks where
  // the last level has full rank in the free columns (the QR's solution) and
  // where it has not (rank_free below the free columns: the pivots fail and the
  // row-wise reduction gives the minimum-norm solution). Against the SVD
  // recursion (u and violations), the KKT certificate with its minimum-norm
  // check, and stationarity of every level's multipliers.
  HcodSolver hcod;
  SvdRecursionSolver svd;
  int failures = 0, full_rank = 0, deficient = 0, compared = 0;
  std::string first;
  for (std::uint32_t seed = 0; seed < 80; ++seed) {
    std::mt19937 rng(900 + seed);
    RandomHlspOptions o;
    o.n = 6 + static_cast<int>(seed % 45);
    o.equality_only = true;
    o.conflict_noise = 0.3;
    const int above = 1 + static_cast<int>(seed % 3);
    int taken = 0;  // rank of the levels above
    for (int k = 0; k < above; ++k) {
      RandomLevelSpec s;
      s.rows = 1 + static_cast<int>((seed + 3 * k) % 6);
      s.rank_free = std::min(s.rows, std::max(1, (o.n - 2) / (above + 1)));
      s.rank_linked = k == 0 ? 0 : 1;
      taken += s.rank_free;
      o.levels.push_back(s);
    }
    const int nf = o.n - taken;
    const bool make_deficient = seed % 2 == 1 && nf >= 2;
    RandomLevelSpec last;
    last.rows = nf + static_cast<int>(seed % 4) * (nf / 2 + 1);  // m >= nf
    last.rank_free = make_deficient ? nf / 2 : nf;
    last.rank_linked = 1;
    o.levels.push_back(last);
    const Problem p = randomHlsp(o, rng);
    // The last level in the free columns of the levels above: its rank there and
    // its conditioning, from an SVD of its rows times a basis of those columns.
    Eigen::MatrixXd above_rows(0, p.n);
    for (int k = 0; k < above; ++k) {
      Eigen::MatrixXd stacked(above_rows.rows() + p.levels[k].rows(), p.n);
      stacked << above_rows, p.levels[k].A;
      above_rows = stacked;
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd_above(above_rows, Eigen::ComputeFullV);
    const int free_cols = p.n - static_cast<int>((svd_above.singularValues().array() > 1e-9).count());
    const Eigen::MatrixXd in_free = p.levels.back().A * svd_above.matrixV().rightCols(free_cols);
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(in_free).singularValues();
    const int last_rank = static_cast<int>((sv.array() > 1e-9 * sv[0]).count());
    ASSERT_GE(p.levels.back().rows(), free_cols) << seed;
    (last_rank == free_cols ? full_rank : deficient) += 1;
    // The SVD recursion keeps its projector explicitly: through an ill-conditioned
    // last level (seed 76: a singular value of 1.9e-6 in the free columns) its
    // rounding reaches the higher levels (level 0 violated by 6.6e-6). There the
    // certificate and the multipliers decide alone.
    const bool svd_reliable = sv[last_rank - 1] > 1e-4 * sv[0];
    const Result& r = hcod.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << seed;
    std::string why = checkMultipliers(p, r);
    KktOptions kkt;
    kkt.check_minimum_norm = true;
    if (const KktReport report = checkKkt(p, r.u, kkt); !report.pass) why += "KKT certificate fails: " + report.summary();
    if (svd_reliable) {
      ++compared;
      why += differencesFromSvdRecursion(p, r, svd);
    }
    if (!why.empty() && failures++ == 0) first = "seed " + std::to_string(seed) + ": " + why;
  }
  std::printf("last level taking every free column: %d of full rank there, %d deficient; %d compared with the SVD recursion\n",
              full_rank, deficient, compared);
  EXPECT_EQ(failures, 0) << first;
  // Both sides of the pivot test: the family covers what it claims.
  EXPECT_GE(full_rank, 30);
  EXPECT_GE(deficient, 20);
  EXPECT_GE(compared, 60);
}

TEST(HcodRobustness, MultipliersOfAKnownProblem) {
  // Level 0: u0 <= 1. Level 1: u0 = 3 (violated by 2). Stationarity:
  // a1^T w1 + a0^T lambda0 = 0 -> w1 = -2 (u0 - 3), lambda0 = 2 >= 0 (upper).
  Problem p;
  p.n = 2;
  p.levels.push_back(level("limit", mat(1, 2, {1, 0}), vec({-kInf}), vec({1.0})));
  p.levels.push_back(eq("target", mat(1, 2, {1, 0}), vec({3.0})));
  HcodSolver solver;
  const Result& r = solver.solve(p);
  ASSERT_EQ(r.status, Status::Optimal);
  ASSERT_EQ(r.lambda.size(), 2u);
  ASSERT_EQ(r.lambda[1].size(), 2);
  EXPECT_NEAR(r.lambda[1][1], -2.0, 1e-12);  // own row: lambda = w
  EXPECT_NEAR(r.lambda[1][0], 2.0, 1e-12);
  // Lower side: u0 >= -1, target -3: lambda0 = -2 <= 0.
  p.levels[0].lb[0] = -1;
  p.levels[0].ub[0] = kInf;
  p.levels[1].lb[0] = p.levels[1].ub[0] = -3;
  const Result& r2 = solver.solve(p);
  ASSERT_EQ(r2.status, Status::Optimal);
  EXPECT_NEAR(r2.lambda[1][1], 2.0, 1e-12);
  EXPECT_NEAR(r2.lambda[1][0], -2.0, 1e-12);
}

}  // namespace
}  // namespace hqp::test
