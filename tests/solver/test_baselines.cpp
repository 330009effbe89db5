// Baseline solvers cross-checked against each other and against the
// independent references of support/: SVD vs COD recursion (eq. 2-3 vs 12-15),
// cascade (eq. 33-36) vs SVD recursion, cascade vs brute-force enumeration,
// KKT certificates on cascade solutions (random and example sets), and the
// certificate itself refusing perturbed solutions.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "brute_force.hpp"
#include "data_paths.hpp"
#include "hqp/baselines.hpp"
#include "hqp/hcod_solver.hpp"
#include "hqp/hlsp_json.hpp"
#include "kkt_certificate.hpp"
#include "random_hlsp.hpp"

namespace hqp::test {
namespace {

double relativeDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / (1.0 + std::max(a.norm(), b.norm()));
}

Problem smallMixedProblem(std::mt19937& rng) {
  RandomHlspOptions o;
  o.n = std::uniform_int_distribution<int>(2, 5)(rng);
  const int levels = std::uniform_int_distribution<int>(1, 3)(rng);
  for (int k = 0; k < levels; ++k) {
    RandomLevelSpec s;
    s.rows = std::uniform_int_distribution<int>(1, 3)(rng);
    s.rank_free = std::uniform_int_distribution<int>(0, s.rows)(rng);
    s.rank_linked = k == 0 ? 0 : std::uniform_int_distribution<int>(0, 2)(rng);
    if (k == 0) s.rank_free = std::max(1, s.rank_free);
    o.levels.push_back(s);
  }
  o.inequality_fraction = 0.6;
  o.bounds_level_vars = std::uniform_int_distribution<int>(0, 1)(rng) * std::min(o.n, 2);
  return randomHlsp(o, rng);
}

// ---------------------------------------------------------------- generators

int rankOf(const Eigen::MatrixXd& M) {
  if (M.rows() == 0) return 0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  svd.setThreshold(1e-9);
  return static_cast<int>(svd.rank());
}

TEST(Baselines, RandomGeneratorControlsRanksAndDependencies) {
  RandomHlspOptions o;
  o.n = 10;
  o.equality_only = true;
  o.levels = {{4, 3, 0}, {5, 1, 2}, {3, 0, 2}};  // rows, free rank, linked rank
  const Problem p = randomHlsp(o, std::uint32_t{11});
  ASSERT_EQ(p.levels.size(), 3u);
  const Eigen::MatrixXd& A0 = p.levels[0].A;
  Eigen::MatrixXd A01(9, 10);
  A01 << A0, p.levels[1].A;
  Eigen::MatrixXd A012(12, 10);
  A012 << A01, p.levels[2].A;
  EXPECT_EQ(rankOf(A0), 3);
  EXPECT_EQ(rankOf(A01) - rankOf(A0), 1);   // level 1 adds its free rank only
  EXPECT_EQ(rankOf(A012), rankOf(A01));     // level 2 depends entirely on levels 0-1
  EXPECT_EQ(rankOf(p.levels[2].A), 2);
  for (const Level& L : p.levels)
    for (int i = 0; i < L.rows(); ++i) EXPECT_TRUE(L.isEquality(i));
}

TEST(Baselines, RandomTrajectoryKeepsItsLayoutAndMovesSlowly) {
  RandomTrajectoryOptions t;
  t.problem.n = 8;
  t.problem.levels = {{3, 3, 0}, {4, 2, 1}};
  t.problem.bounds_level_vars = 8;
  t.steps = 20;
  const std::vector<Problem> steps = randomTrajectory(t, std::uint32_t{5});
  for (std::size_t s = 1; s < steps.size(); ++s) {
    ASSERT_EQ(steps[s].levels.size(), steps[0].levels.size());
    for (std::size_t k = 0; k < steps[s].levels.size(); ++k) {
      const Level& a = steps[s - 1].levels[k];
      const Level& b = steps[s].levels[k];
      ASSERT_EQ(a.rows(), b.rows());
      EXPECT_LT((a.A - b.A).norm(), 0.1);
      for (int i = 0; i < a.rows(); ++i) EXPECT_EQ(a.isEquality(i), b.isEquality(i));
    }
  }
  EXPECT_GT((steps.front().levels[2].A - steps.back().levels[2].A).norm(), 1e-3);
}

// ---------------------------------------------------------------- equality stacks

TEST(Baselines, SvdAndCodRecursionsAgreeOnRandomEqualityStacks) {
  SvdRecursionSolver svd;
  CodRecursionSolver cod;
  for (std::uint32_t seed = 1; seed <= 300; ++seed) {
    std::mt19937 rng(seed);
    const Problem problem = randomHlsp(randomLayout(rng, 3, 30, /*equality_only=*/true), rng);
    const Result a = svd.solve(problem);
    const Result b = cod.solve(problem);
    ASSERT_EQ(a.status, Status::Optimal) << "seed " << seed << ": " << a.message;
    ASSERT_EQ(b.status, Status::Optimal) << "seed " << seed << ": " << b.message;
    EXPECT_LT(relativeDistance(a.u, b.u), 1e-8) << "seed " << seed;
    const ViolationComparison c = compareViolations(problem, a.w, b.w);
    EXPECT_TRUE(c.agree) << "seed " << seed << ": " << c.message;
  }
}

TEST(Baselines, CascadeAgreesWithSvdRecursionOnEqualityStacks) {
  SvdRecursionSolver svd;
  CascadeSolver cascade;
  for (std::uint32_t seed = 1; seed <= 150; ++seed) {
    std::mt19937 rng(seed);
    const Problem problem = randomHlsp(randomLayout(rng, 3, 20, /*equality_only=*/true), rng);
    const Result a = svd.solve(problem);
    const Result b = cascade.solve(problem);
    ASSERT_EQ(b.status, Status::Optimal) << "seed " << seed << ": " << b.message;
    EXPECT_LT(relativeDistance(a.u, b.u), 1e-7) << "seed " << seed;  // both minimum-norm
    const ViolationComparison c = compareViolations(problem, a.w, b.w);
    EXPECT_TRUE(c.agree) << "seed " << seed << ": " << c.message;
  }
}

TEST(Baselines, RecursionsHandleCompatibleFullyDependentAndConflictingLevels) {
  // Level 1: u0 + u1 = 1. Level 2: the same row twice as 2 (conflict) and u2 = 3.
  Problem p;
  p.n = 3;
  p.levels.emplace_back("top", 3);
  p.levels[0].addRow(Eigen::RowVector3d(1, 1, 0), 1, 1);
  p.levels.emplace_back("conflict", 3);
  p.levels[1].addRow(Eigen::RowVector3d(2, 2, 0), 4, 4);  // wants u0 + u1 = 2
  p.levels[1].addRow(Eigen::RowVector3d(0, 0, 1), 3, 3);
  for (const char* method : {"svd", "cod", "cascade"}) {
    auto solver = makeSolver(method);
    const Result& r = solver->solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << method << ": " << r.message;
    EXPECT_NEAR(r.u[0], 0.5, 1e-12) << method;  // minimum norm within u0 + u1 = 1
    EXPECT_NEAR(r.u[1], 0.5, 1e-12) << method;
    EXPECT_NEAR(r.u[2], 3.0, 1e-12) << method;
    EXPECT_NEAR(r.w[1][0], -2.0, 1e-12) << method;  // the conflict is left to the lower level
  }
}

// ---------------------------------------------------------------- inequalities

TEST(Baselines, CascadeAgreesWithBruteForceOnSmallMixedProblems) {
  CascadeSolver cascade;
  int compared = 0;
  for (std::uint32_t seed = 1; seed <= 300; ++seed) {
    std::mt19937 rng(seed);
    const Problem problem = smallMixedProblem(rng);
    const BruteForceResult exact = bruteForceSolve(problem);
    ASSERT_TRUE(exact.ok) << "seed " << seed << ": " << exact.message;
    const Result& r = cascade.solve(problem);
    ASSERT_EQ(r.status, Status::Optimal) << "seed " << seed << ": " << r.message;
    const ViolationComparison c = compareViolations(problem, exact.w, r.w);
    EXPECT_TRUE(c.agree) << "seed " << seed << ": " << c.message;
    EXPECT_LT(relativeDistance(exact.u, r.u), 1e-6) << "seed " << seed;
    ++compared;
  }
  EXPECT_EQ(compared, 300);
}

TEST(Baselines, CascadeAndBruteForceOnHandMadeDegenerateCases) {
  Problem p;
  p.n = 2;
  // Level 0: contradictory inequalities u0 >= 1 and u0 <= -1 (least violation: u0 = 0),
  // plus the same row duplicated (exact dependency inside the level).
  p.levels.emplace_back("contradiction", 2);
  p.levels[0].addRow(Eigen::RowVector2d(1, 0), 1, kInf);
  p.levels[0].addRow(Eigen::RowVector2d(1, 0), -kInf, -1);
  p.levels[0].addRow(Eigen::RowVector2d(1, 0), -kInf, -1);
  // Level 1: u1 <= 2 (inactive at the minimum norm) and u0 + u1 = 1 (dependent on level 0 partially).
  p.levels.emplace_back("rest", 2);
  p.levels[1].addRow(Eigen::RowVector2d(0, 1), -kInf, 2);
  p.levels[1].addRow(Eigen::RowVector2d(1, 1), 1, 1);
  const BruteForceResult exact = bruteForceSolve(p);
  ASSERT_TRUE(exact.ok) << exact.message;
  CascadeSolver cascade;
  const Result& r = cascade.solve(p);
  ASSERT_EQ(r.status, Status::Optimal) << r.message;
  EXPECT_NEAR(r.u[0], -1.0 / 3.0, 1e-9);  // minimises (u0-1)^2 + 2 (u0+1)^2
  EXPECT_NEAR(r.u[1], 4.0 / 3.0, 1e-9);
  EXPECT_LT(relativeDistance(exact.u, r.u), 1e-9);
  EXPECT_TRUE(checkKkt(p, r.u, {1e-8, 1e-7, true}).pass);
}

TEST(Baselines, KktCertificatesPassForCascadeOnMediumRandomProblems) {
  CascadeSolver cascade;
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    std::mt19937 rng(seed);
    RandomHlspOptions o = randomLayout(rng, 8, 25, /*equality_only=*/false);
    o.bounds_level_vars = seed % 2 ? o.n : 0;
    o.inequality_fraction = 0.5;
    const Problem problem = randomHlsp(o, rng);
    const Result& r = cascade.solve(problem);
    ASSERT_EQ(r.status, Status::Optimal) << "seed " << seed << ": " << r.message;
    KktOptions kkt;
    kkt.check_minimum_norm = true;
    const KktReport report = checkKkt(problem, r.u, kkt);
    EXPECT_TRUE(report.pass) << "seed " << seed << "\n" << report.summary();
  }
}

TEST(Baselines, CascadeOnTrajectoriesWithRowsComingAndGoing) {
  RandomTrajectoryOptions t;
  t.problem.n = 12;
  t.problem.levels = {{4, 3, 0}, {5, 2, 2}, {12, 12, 3}};
  t.problem.bounds_level_vars = 12;
  t.steps = 40;
  t.toggle_probability = 0.1;
  const std::vector<Problem> steps = randomTrajectory(t, std::uint32_t{7});
  ASSERT_EQ(steps.size(), 40u);
  CascadeSolver cascade;
  bool rows_changed = false;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    ASSERT_FALSE(validate(steps[s]).has_value());
    if (s > 0 && steps[s].totalRows() != steps[s - 1].totalRows()) rows_changed = true;
    const Result& r = cascade.solve(steps[s]);
    ASSERT_EQ(r.status, Status::Optimal) << "step " << s << ": " << r.message;
    EXPECT_TRUE(checkKkt(steps[s], r.u).pass) << "step " << s;
  }
  EXPECT_TRUE(rows_changed);
}

// ---------------------------------------------------------------- example sets

void checkExampleSet(const std::string& name) {
  std::vector<ProblemEntry> entries;
  std::vector<Solution> references;
  std::string error;
  ASSERT_TRUE(readProblemFile(dataPath("hlsp_examples/" + name + ".jsonl"), entries, error)) << error;
  ASSERT_TRUE(readSolutionFile(dataPath("hlsp_examples/" + name + ".ref.jsonl"), references, error)) << error;
  ASSERT_EQ(entries.size(), references.size());
  CascadeSolver cascade;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    ASSERT_TRUE(entries[i].ok()) << entries[i].error->message;
    const Problem& problem = entries[i].problem;
    const Result& r = cascade.solve(problem);
    ASSERT_EQ(r.status, Status::Optimal) << name << " #" << i << ": " << r.message;
    const KktReport report = checkKkt(problem, r.u);
    EXPECT_TRUE(report.pass) << name << " #" << i << "\n" << report.summary();
    const ViolationComparison c = compareViolations(problem, r.w, references[i].w);
    EXPECT_TRUE(c.agree) << name << " #" << i << ": " << c.message;
    EXPECT_TRUE(checkKkt(problem, references[i].x).pass) << name << " #" << i << " (reference)";
  }
}

TEST(Baselines, CascadeOnExamplePaperEq) { checkExampleSet("paper_eq"); }
TEST(Baselines, CascadeOnExampleHumanoid) { checkExampleSet("humanoid"); }
TEST(Baselines, CascadeOnExampleCollision) { checkExampleSet("collision"); }
TEST(Baselines, CascadeOnExampleDegenerate) { checkExampleSet("degenerate"); }
TEST(Baselines, CascadeOnExampleTrajectory) { checkExampleSet("traj_humanoid"); }

// ---------------------------------------------------------------- the checker checked

TEST(Baselines, KktCertificateRefusesPerturbedSolutions) {
  CascadeSolver cascade;
  int refused = 0, tried = 0;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    RandomHlspOptions o = randomLayout(rng, 6, 15, false);
    o.levels.push_back({o.n, o.n, 0});  // a last full-rank level: the optimum is unique
    const Problem problem = randomHlsp(o, rng);
    const Result& r = cascade.solve(problem);
    ASSERT_EQ(r.status, Status::Optimal) << r.message;
    ASSERT_TRUE(checkKkt(problem, r.u).pass) << "seed " << seed;
    Eigen::VectorXd direction = Eigen::VectorXd::NullaryExpr(problem.n, [&] { return std::normal_distribution<double>()(rng); });
    const Eigen::VectorXd perturbed = r.u + 1e-3 * direction.normalized();
    ++tried;
    if (!checkKkt(problem, perturbed).pass) ++refused;
  }
  EXPECT_EQ(refused, tried);
}

TEST(Baselines, KktCertificateConvergesWithMoreHeldRowsThanVariables) {
  // Step 896 of paper_selfcollision_below_scenario.json (tests/data/certificate/README.md):
  // 44 rows held above min_velocity in 38 variables. The multiplier search
  // (Lawson-Hanson) cycled there to its cap, a column entering and leaving at
  // once, and the certificate failed the cascade's and the HCOD's answer
  // (relative residual 1.9e-2) although both agree to 1e-11; with such columns
  // left out until x moves, it converges and both pass (9.2e-10).
  Problem p;
  std::string why;
  ASSERT_TRUE(readOneProblem("certificate/paper_selfcollision_below_step896.jsonl", p, why)) << why;
  const Result cascade = CascadeSolver().solve(p);
  ASSERT_EQ(cascade.status, Status::Optimal) << cascade.message;
  SolverOptions options;
  options.time_warm_start = false;
  const Result hcod = HcodSolver(options).solve(p);
  ASSERT_EQ(hcod.status, Status::Optimal) << hcod.message;
  EXPECT_TRUE(compareViolations(p, cascade.w, hcod.w).agree);
  for (const Result* r : {&cascade, &hcod}) {
    const KktReport report = checkKkt(p, r->u);
    EXPECT_TRUE(report.pass) << report.summary();
    for (const KktLevelReport& level : report.levels) EXPECT_TRUE(level.converged) << "level " << level.level;
  }
}

TEST(Baselines, KktMinimumNormCheckSeesNullSpaceMoves) {
  // One equality level u0 + u1 = 2: every (1 + t, 1 - t) is optimal, only t = 0 has minimum norm.
  Problem p;
  p.n = 2;
  p.levels.emplace_back("task", 2);
  p.levels[0].addRow(Eigen::RowVector2d(1, 1), 2, 2);
  KktOptions with_norm;
  with_norm.check_minimum_norm = true;
  EXPECT_TRUE(checkKkt(p, Eigen::Vector2d(1, 1), with_norm).pass);
  EXPECT_TRUE(checkKkt(p, Eigen::Vector2d(1.5, 0.5)).pass);
  EXPECT_FALSE(checkKkt(p, Eigen::Vector2d(1.5, 0.5), with_norm).pass);
  EXPECT_FALSE(checkKkt(p, Eigen::Vector2d(1.2, 1.0)).pass);
  // An inequality held with the wrong multiplier sign: level 0: u0 <= 1; level 1: u0 = 0.
  // At u0 = 1 level 1 is violated although moving u0 down is allowed.
  Problem q;
  q.n = 1;
  q.levels.emplace_back("bound", 1);
  q.levels[0].addRow(Eigen::RowVectorXd::Constant(1, 1.0), -kInf, 1);
  q.levels.emplace_back("target", 1);
  q.levels[1].addRow(Eigen::RowVectorXd::Constant(1, 1.0), 0, 0);
  EXPECT_FALSE(checkKkt(q, Eigen::VectorXd::Constant(1, 1.0)).pass);
  EXPECT_TRUE(checkKkt(q, Eigen::VectorXd::Constant(1, 0.0)).pass);
  // The same bound with a target beyond it: u0 = 1 is optimal (multiplier >= 0).
  q.levels[1].lb[0] = q.levels[1].ub[0] = 3;
  EXPECT_TRUE(checkKkt(q, Eigen::VectorXd::Constant(1, 1.0)).pass);
}

TEST(Baselines, CompareViolationsUsesTheSpecTolerance) {
  Problem p;
  p.n = 1;
  p.levels.emplace_back("l", 1);
  p.levels[0].addRow(Eigen::RowVectorXd::Constant(1, 1.0), 1000, 1000);
  const std::vector<Eigen::VectorXd> a{Eigen::VectorXd::Constant(1, 1.0)};
  const std::vector<Eigen::VectorXd> b{Eigen::VectorXd::Constant(1, 1.0 + 5e-4)};  // allowed: 1e-6 * 1001
  const std::vector<Eigen::VectorXd> c{Eigen::VectorXd::Constant(1, 1.0 + 2e-3)};
  EXPECT_TRUE(compareViolations(p, a, b).agree);
  EXPECT_FALSE(compareViolations(p, a, c).agree);
}

// ---------------------------------------------------------------- statuses

TEST(Baselines, RecursionsRefuseInequalitiesNamingLevelAndRow) {
  Problem p;
  p.n = 2;
  p.levels.emplace_back("eq", 2);
  p.levels[0].addRow(Eigen::RowVector2d(1, 0), 0, 0);
  p.levels.emplace_back("limits", 2);
  p.levels[1].addRow(Eigen::RowVector2d(0, 1), 0, 0);
  p.levels[1].addRow(Eigen::RowVector2d(0, 1), -1, 1);
  for (const char* method : {"svd", "cod"}) {
    auto solver = makeSolver(method);
    const Result& r = solver->solve(p);
    EXPECT_EQ(r.status, Status::Unsupported) << method;
    EXPECT_NE(r.message.find("level 1"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("row 1"), std::string::npos) << r.message;
  }
}

TEST(Baselines, InvalidInputIsRefusedWithItsPlace) {
  Problem nan_problem;
  nan_problem.n = 2;
  nan_problem.levels.emplace_back("a", 2);
  nan_problem.levels[0].addRow(Eigen::RowVector2d(1, std::nan("")), 0, 0);
  Problem crossed = nan_problem;
  crossed.levels[0].A(0, 1) = 1;
  crossed.levels[0].lb[0] = 2;
  crossed.levels[0].ub[0] = 1;
  Problem sizes = crossed;
  sizes.levels[0].lb.resize(3);
  for (const char* method : {"svd", "cod", "cascade"}) {
    auto solver = makeSolver(method);
    for (const Problem* p : {&nan_problem, &crossed, &sizes}) {
      const Result& r = solver->solve(*p);
      EXPECT_EQ(r.status, Status::InvalidInput) << method;
      EXPECT_NE(r.message.find("level 0"), std::string::npos) << method << ": " << r.message;
    }
  }
}

TEST(Baselines, CascadeStopsAtItsIterationCap) {
  std::mt19937 rng(3);
  RandomHlspOptions o = randomLayout(rng, 15, 15, false);
  o.bounds_level_vars = 15;
  const Problem problem = randomHlsp(o, rng);
  SolverOptions options;
  options.max_iterations = 2;
  CascadeSolver capped(options);
  const Result& r = capped.solve(problem);
  EXPECT_EQ(r.status, Status::MaxIterations) << r.message;
  EXPECT_LE(r.iterations, 2);
  EXPECT_EQ(r.u.size(), problem.n);
}

}  // namespace
}  // namespace hqp::test
