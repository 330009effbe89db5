// The HCOD solver against references that do not share its code, on random
// HLSPs with controlled rank deficiency, conflicts between levels and
// inequality activity (support/random_hlsp.hpp):
//   - brute-force enumeration of active sets on small problems (violations per
//     level and the minimum-norm x),
//   - the dense cascade ("from scratch") on medium problems (n 10-40, up to 6
//     levels, equalities, one- and two-sided inequalities, a bounds level),
//   - the SVD recursion (eq. 2-3) on equality-only stacks (both minimum norm:
//     x itself must agree),
//   - the per-level KKT certificate with the minimum-norm check on every HCOD
//     solution,
//   - degenerate families modelled on what made SOTH fail (exact linear
//     dependencies between levels, duplicated rows, rows duplicated across
//     levels, zero rows, conflicting equalities, infeasible first level): every
//     one must be solved (status Optimal, finite, certified). Failures are
//     counted, the first ones printed with their seed, and the count asserted 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "brute_force.hpp"
#include "hqp/baselines.hpp"
#include "hqp/hcod_solver.hpp"
#include "kkt_certificate.hpp"
#include "random_hlsp.hpp"

namespace hqp::test {
namespace {

double relativeDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / (1.0 + std::max(a.norm(), b.norm()));
}

int uniformInt(std::mt19937& rng, int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }
double uniform(std::mt19937& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }

int inequalityRows(const Problem& p) {
  int count = 0;
  for (const Level& L : p.levels)
    for (int i = 0; i < L.rows(); ++i) count += L.isEquality(i) ? 0 : 1;
  return count;
}

/// Collects failures of one family, prints the first few with their seeds.
struct FailureLog {
  explicit FailureLog(std::string name) : family(std::move(name)) {}
  std::string family;
  int cases = 0;
  int failures = 0;
  std::vector<std::string> first;
  void fail(std::uint32_t seed, const std::string& what) {
    ++failures;
    if (first.size() < 8) {
      std::ostringstream os;
      os << family << " seed " << seed << ": " << what;
      first.push_back(os.str());
    }
  }
  void expectNone() const {
    std::ostringstream os;
    for (const std::string& s : first) os << "  " << s << "\n";
    EXPECT_EQ(failures, 0) << family << ": " << failures << " of " << cases << " cases failed\n" << os.str();
    EXPECT_GT(cases, 0) << family;
  }
};

/// Status, finiteness and the KKT certificate (minimum norm included) of an
/// HCOD result. Returns an empty string when everything holds.
std::string certify(const Problem& p, const Result& r) {
  if (r.status != Status::Optimal) return std::string("status ") + toString(r.status) + " (" + r.message + ")";
  if (r.u.size() != p.n || !r.u.allFinite()) return "u not finite or wrong size";
  if (r.w.size() != p.levels.size()) return "w has the wrong number of levels";
  for (std::size_t k = 0; k < r.w.size(); ++k)
    if (r.w[k].size() != p.levels[k].rows() || !r.w[k].allFinite()) return "w[" + std::to_string(k) + "] bad";
  KktOptions kkt;
  kkt.check_minimum_norm = true;
  const KktReport report = checkKkt(p, r.u, kkt);
  if (!report.pass) return "KKT certificate fails:\n" + report.summary();
  return {};
}

// ------------------------------------------------------------ brute force

Problem smallProblem(std::mt19937& rng, bool degenerate) {
  for (;;) {
    RandomHlspOptions o;
    o.n = uniformInt(rng, 2, 5);
    const int levels = uniformInt(rng, 1, 3);
    for (int k = 0; k < levels; ++k) {
      RandomLevelSpec s;
      s.rows = uniformInt(rng, 1, 3);
      s.rank_free = uniformInt(rng, degenerate ? 0 : 1, s.rows);
      s.rank_linked = k == 0 ? 0 : uniformInt(rng, 0, s.rows);
      if (k == 0) s.rank_free = std::max(1, s.rank_free);
      if (s.rank_free == 0) s.rank_linked = std::max(1, s.rank_linked);
      o.levels.push_back(s);
    }
    o.inequality_fraction = uniform(rng, 0.2, 0.9);
    o.two_sided_fraction = 0.4;
    o.activity = uniform(rng, 0.3, 0.9);
    o.conflict_noise = uniformInt(rng, 0, 2) == 0 ? 0.0 : 0.4;
    o.bounds_level_vars = uniformInt(rng, 0, 1) * std::min(o.n, uniformInt(rng, 1, 3));
    Problem p = randomHlsp(o, rng);
    if (inequalityRows(p) <= 8) return p;  // keeps the enumeration (3^rows) small
  }
}

void compareWithBruteForce(const std::string& family, bool degenerate, int count, std::uint32_t base_seed) {
  FailureLog log(family);
  HcodSolver hcod;
  for (int c = 0; c < count; ++c) {
    const std::uint32_t seed = base_seed + c;
    std::mt19937 rng(seed);
    const Problem p = smallProblem(rng, degenerate);
    const BruteForceResult bf = bruteForceSolve(p);
    ASSERT_TRUE(bf.ok) << family << " seed " << seed << ": " << bf.message;
    ++log.cases;
    hcod.reset();
    const Result& r = hcod.solve(p);
    if (const std::string why = certify(p, r); !why.empty()) { log.fail(seed, why); continue; }
    const ViolationComparison cmp = compareViolations(p, r.w, bf.w);
    if (!cmp.agree) { log.fail(seed, "violations differ from brute force: " + cmp.message); continue; }
    const double dx = relativeDistance(r.u, bf.u);
    if (dx > 1e-6) log.fail(seed, "x differs from the brute-force minimum-norm optimum by " + std::to_string(dx));
  }
  log.expectNone();
}

TEST(HcodRandom, SmallProblemsMatchBruteForce) { compareWithBruteForce("small", false, 400, 1000); }

TEST(HcodRandom, SmallRankDeficientProblemsMatchBruteForce) {
  compareWithBruteForce("small-rank-deficient", true, 400, 5000);
}

// --------------------------------------------------------------- cascade

RandomHlspOptions mediumLayout(std::mt19937& rng) {
  RandomHlspOptions o = randomLayout(rng, 10, 40, /*equality_only=*/false, 6);
  o.inequality_fraction = uniform(rng, 0.2, 0.8);
  o.two_sided_fraction = uniform(rng, 0.0, 0.6);
  o.activity = uniform(rng, 0.2, 0.8);
  o.conflict_noise = uniformInt(rng, 0, 3) == 0 ? 0.0 : uniform(rng, 0.05, 0.5);
  const int bounds = uniformInt(rng, 0, 2);
  o.bounds_level_vars = bounds == 0 ? 0 : (bounds == 1 ? o.n / 2 : o.n);
  return o;
}

/// An HCOD result r of p against the cascade's ref: certified, the same
/// violations level by level and, with compare_x, the same minimum-norm u.
/// what prefixes the failure messages.
void checkAgainstCascade(const Problem& p, const Result& r, const Result& ref, std::uint32_t seed, bool compare_x,
                         const std::string& what, FailureLog& log) {
  if (const std::string why = certify(p, r); !why.empty()) return log.fail(seed, what + why);
  const ViolationComparison cmp = compareViolations(p, r.w, ref.w);
  if (!cmp.agree) return log.fail(seed, what + "violations differ from the cascade: " + cmp.message);
  if (!compare_x) return;
  const double dx = relativeDistance(r.u, ref.u);
  if (dx > 1e-6) log.fail(seed, what + "x differs from the cascade's minimum-norm optimum by " + std::to_string(dx));
}

/// A cold HCOD solve of p against the cascade's solution ref (checkAgainstCascade).
/// Counts the active inequality rows.
void compareWithCascade(const Problem& p, const Result& ref, std::uint32_t seed, HcodSolver& hcod, FailureLog& log,
                        int& active_inequalities) {
  ASSERT_EQ(ref.status, Status::Optimal) << "cascade reference, seed " << seed << ": " << ref.message;
  hcod.reset();
  const Result& r = hcod.solve(p);
  for (const auto& level : r.active)
    for (const ActiveRow& a : level) active_inequalities += a.side != BoundSide::Equality;
  checkAgainstCascade(p, r, ref, seed, true, "", log);
}

void compareWithCascade(const Problem& p, std::uint32_t seed, HcodSolver& hcod, CascadeSolver& cascade, FailureLog& log,
                        int& active_inequalities) {
  compareWithCascade(p, cascade.solve(p), seed, hcod, log, active_inequalities);
}

TEST(HcodRandom, MediumProblemsMatchCascade) {
  FailureLog log("medium-vs-cascade");
  HcodSolver hcod;
  CascadeSolver cascade;
  int with_bounds = 0, two_sided = 0, max_levels = 0, active_inequalities = 0;
  for (int c = 0; c < 150; ++c) {
    const std::uint32_t seed = 20000 + c;
    std::mt19937 rng(seed);
    const RandomHlspOptions o = mediumLayout(rng);
    const Problem p = randomHlsp(o, rng);
    ++log.cases;
    with_bounds += o.bounds_level_vars > 0;
    max_levels = std::max<int>(max_levels, static_cast<int>(p.levels.size()));
    for (const Level& L : p.levels)
      for (int i = 0; i < L.rows(); ++i) two_sided += std::isfinite(L.lb[i]) && std::isfinite(L.ub[i]) && !L.isEquality(i);
    compareWithCascade(p, seed, hcod, cascade, log, active_inequalities);
  }
  log.expectNone();
  // The family really covers what it claims.
  EXPECT_GT(with_bounds, 50);
  EXPECT_GT(two_sided, 100);
  EXPECT_GE(max_levels, 6);
  EXPECT_GT(active_inequalities, 300);
}

TEST(HcodRandom, ScaledIdentityLastLevelMatchesCascade) {
  // A last level c u = t over every variable (velocity minimisation when t = 0, a posture task
  // otherwise), its rows in a shuffled order: its objective is strictly convex, so the solver
  // skips the minimum-norm stage (ActiveSearch::min_norm_stage_). The optimum must still be the
  // cascade's, u included, and certified.
  FailureLog log("identity-last-vs-cascade");
  HcodSolver hcod;
  CascadeSolver cascade;
  int active_inequalities = 0, nonzero_targets = 0;
  for (int c = 0; c < 80; ++c) {
    const std::uint32_t seed = 27000 + c;
    std::mt19937 rng(seed);
    Problem p = randomHlsp(mediumLayout(rng), rng);
    const int n = p.n;
    Level id;
    id.name = "identity";
    id.A = Eigen::MatrixXd::Zero(n, n);
    std::vector<int> vars(n);
    for (int j = 0; j < n; ++j) vars[j] = j;
    std::shuffle(vars.begin(), vars.end(), rng);
    const double coef = (uniformInt(rng, 0, 1) == 0 ? 1.0 : -1.0) * uniform(rng, 0.1, 2.0);
    const bool zero_target = uniformInt(rng, 0, 1) == 0;
    id.lb.resize(n);
    for (int i = 0; i < n; ++i) {
      id.A(i, vars[i]) = coef;
      id.lb[i] = zero_target ? 0.0 : uniform(rng, -1.0, 1.0);
    }
    id.ub = id.lb;
    nonzero_targets += !zero_target;
    p.levels.push_back(id);
    ++log.cases;
    compareWithCascade(p, seed, hcod, cascade, log, active_inequalities);
  }
  log.expectNone();
  EXPECT_GT(active_inequalities, 150);
  EXPECT_GT(nonzero_targets, 20);
}

TEST(HcodRandom, StageIterationsAddUpToTheSearchsIterations) {
  // Result::stage_iterations: one entry per level and one for the minimum-norm stage; a cold
  // solve's iterations are all in the stages, a warm one's also in the replay before them; the
  // equality-only fast path and a scaled-identity last level leave the minimum-norm stage at 0.
  HcodSolver cold;
  SolverOptions warm_options;
  warm_options.time_warm_start = true;
  HcodSolver warm(warm_options);
  int with_min_norm = 0, replayed = 0;
  for (int c = 0; c < 60; ++c) {
    const std::uint32_t seed = 28000 + c;
    std::mt19937 rng(seed);
    const Problem p = randomHlsp(mediumLayout(rng), rng);
    cold.reset();
    const Result& r = cold.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << "seed " << seed;
    ASSERT_EQ(r.stage_iterations.size(), p.levels.size() + 1) << "seed " << seed;
    int sum = 0;
    for (int it : r.stage_iterations) {
      EXPECT_GE(it, 0) << "seed " << seed;
      sum += it;
    }
    EXPECT_EQ(sum, r.iterations) << "seed " << seed;
    with_min_norm += r.stage_iterations.back() > 0;
    // The same problem again with the time warm start: certified by the replay, or searched
    // from it; its stages never count more than the solve.
    warm.solve(p);
    const Result& w = warm.solve(p);
    ASSERT_EQ(w.status, Status::Optimal) << "seed " << seed;
    int wsum = 0;
    for (int it : w.stage_iterations) wsum += it;
    EXPECT_LE(wsum, w.iterations) << "seed " << seed;
    replayed += wsum < w.iterations;
  }
  EXPECT_GT(with_min_norm, 10);  // the family has stacks whose minimum-norm stage runs
  EXPECT_GT(replayed, 30);       // and the replay certifies most re-solves
  // Equality-only stack: the fast path, no iteration anywhere.
  std::mt19937 rng(28999);
  RandomHlspOptions eq = randomLayout(rng, 10, 20, /*equality_only=*/true, 4);
  const Problem pe = randomHlsp(eq, rng);
  cold.reset();
  const Result& re = cold.solve(pe);
  ASSERT_EQ(re.status, Status::Optimal);
  EXPECT_EQ(re.iterations, 0);
  for (int it : re.stage_iterations) EXPECT_EQ(it, 0);
}

/// An equality level of `rows` rows: rank_free independent of the levels
/// above, rank_linked built from their rows.
RandomLevelSpec equalityLevelSpec(int rows, int rank_free, int rank_linked) {
  RandomLevelSpec spec;
  spec.rows = rows;
  spec.rank_free = rank_free;
  spec.rank_linked = rank_linked;
  spec.inequality_fraction = 0.0;
  return spec;
}

/// The layout of hqp-bench's scale cases over n variables: bounds on n / 4 of
/// them, a level of inequality rows, the given equality tasks, then a last
/// level of n dense equality rows.
RandomHlspOptions denseLastLevelStack(int n, int inequality_rows, const std::vector<RandomLevelSpec>& tasks,
                                      const RandomLevelSpec& last) {
  RandomHlspOptions o;
  o.n = n;
  o.inequality_fraction = 0.5;
  o.two_sided_fraction = 0.3;
  o.activity = 0.3;
  o.conflict_noise = 0.2;
  o.bounds_level_vars = n / 4;
  RandomLevelSpec ineq;
  ineq.rows = inequality_rows;
  ineq.inequality_fraction = 1.0;
  o.levels = {ineq};
  o.levels.insert(o.levels.end(), tasks.begin(), tasks.end());
  o.levels.push_back(last);
  return o;
}

/// Levels of 48 rows and more: their blocks are factorised with matrix
/// products (V^T V and X V T of the compact-WY code, block_reflector.hpp)
/// instead of one product per reflection, and from 64 rows and free columns
/// on the rows below each panel of 32 receive its reflections at once
/// (decomposition.cpp): paths that the medium problems never reach.
TEST(HcodRandom, LargeBlocksMatchCascade) {
  FailureLog log("large-vs-cascade");
  HcodSolver hcod;
  CascadeSolver cascade;
  int active_inequalities = 0;
  for (int c = 0; c < 8; ++c) {
    const std::uint32_t seed = 27000 + c;
    std::mt19937 rng(seed);
    const int n = uniformInt(rng, 90, 110);
    // The last level has more rows than free columns: N rows, and a 48+ row reduction.
    const RandomHlspOptions o =
        denseLastLevelStack(n, n / 5, {equalityLevelSpec(6, 4, 2)}, equalityLevelSpec(n, n - 8, 8));
    const Problem p = randomHlsp(o, rng);
    ++log.cases;
    compareWithCascade(p, seed, hcod, cascade, log, active_inequalities);
  }
  log.expectNone();
  EXPECT_GT(active_inequalities, 40);
}

/// A last level of as many dense rows as variables (the scale cases of
/// hqp-bench) takes every free column: from 16 of them on, its block is
/// decomposed by a QR from the left (decomposition.cpp, factorizeByLeftQr)
/// when its pivots are clear of the rank threshold, and by the row-wise
/// reduction otherwise (here a last level of rank n / 4, below the free
/// columns). Cold and time-warm solves along a drifting trajectory, against
/// the cascade.
TEST(HcodRandom, DenseLastLevelTakingEveryFreeColumnMatchesCascade) {
  FailureLog log("dense-last-level");
  HcodSolver cold;
  SolverOptions warm_options;
  warm_options.time_warm_start = true;
  HcodSolver warm(warm_options);
  CascadeSolver cascade;
  int active_inequalities = 0;
  for (int c = 0; c < 4; ++c) {
    const std::uint32_t seed = 28000 + c;
    std::mt19937 rng(seed);
    const int n = uniformInt(rng, 84, 90);
    const RandomLevelSpec task = equalityLevelSpec(6, 6, 0);
    const RandomHlspOptions o =
        denseLastLevelStack(n, n / 4, {task, task}, equalityLevelSpec(n, c % 2 == 0 ? n : n / 4, 0));
    const RandomHlspModel model(o, rng, 0.05);
    warm.reset();
    for (int step = 0; step < 3; ++step) {
      const Problem p = model.problem(0.1 * step);
      ++log.cases;
      const Result ref = cascade.solve(p);
      compareWithCascade(p, ref, seed, cold, log, active_inequalities);
      // Time-warm: the same violations (among equal optima it may keep the previous u).
      checkAgainstCascade(p, warm.solve(p), ref, seed, false, "time-warm step " + std::to_string(step) + ": ", log);
    }
  }
  log.expectNone();
  EXPECT_GT(active_inequalities, 50);
}

// ----------------------------------------------------------- SVD recursion

TEST(HcodRandom, EqualityStacksMatchSvdRecursion) {
  FailureLog log("equality-vs-svd");
  HcodSolver hcod;
  SvdRecursionSolver svd;
  CodRecursionSolver cod;
  for (int c = 0; c < 300; ++c) {
    const std::uint32_t seed = 30000 + c;
    std::mt19937 rng(seed);
    RandomHlspOptions o = randomLayout(rng, 3, 40, /*equality_only=*/true, 6);
    o.conflict_noise = uniformInt(rng, 0, 2) == 0 ? 0.0 : 0.3;
    const Problem p = randomHlsp(o, rng);
    ++log.cases;
    const Result ref = svd.solve(p);
    ASSERT_EQ(ref.status, Status::Optimal) << "svd reference, seed " << seed;
    const Result& r = hcod.solve(p);
    if (const std::string why = certify(p, r); !why.empty()) { log.fail(seed, why); continue; }
    const ViolationComparison cmp = compareViolations(p, r.w, ref.w);
    if (!cmp.agree) { log.fail(seed, "violations differ from the SVD recursion: " + cmp.message); continue; }
    const double dx = relativeDistance(r.u, ref.u);
    if (dx > 1e-7) { log.fail(seed, "x differs from the SVD recursion by " + std::to_string(dx)); continue; }
    const Result& rc = cod.solve(p);
    if (rc.status != Status::Optimal || relativeDistance(r.u, rc.u) > 1e-7)
      log.fail(seed, "x differs from the COD recursion by " + std::to_string(relativeDistance(r.u, rc.u)));
  }
  log.expectNone();
}

// ------------------------------------------------------- degenerate families
//
// Built from random problems by editing rows, so that the degeneracy is exact
// (bit-identical rows, exact zero rows, exactly repeated constraints).

void duplicateRow(Level& to, const Level& from, int i, double shift) {
  to.addRow(from.A.row(i), from.lb[i] + shift, from.ub[i] + shift);
}

enum class Family {
  LinkedLevels,        // levels made only of combinations of higher levels' rows, conflicting targets
  DuplicatedRows,      // rows repeated inside their level (same bounds)
  DuplicatedAcross,    // rows of a level repeated in a lower level (same or shifted bounds)
  ZeroRows,            // exact zero rows, satisfiable or not, equalities and inequalities
  ConflictingEqs,      // the same row twice in a level with different targets
  InfeasibleFirst,     // contradictory inequalities and equalities at the first level
  Everything,          // all of the above at once
};

const char* familyName(Family f) {
  switch (f) {
    case Family::LinkedLevels: return "linked-levels";
    case Family::DuplicatedRows: return "duplicated-rows";
    case Family::DuplicatedAcross: return "duplicated-across-levels";
    case Family::ZeroRows: return "zero-rows";
    case Family::ConflictingEqs: return "conflicting-equalities";
    case Family::InfeasibleFirst: return "infeasible-first-level";
    case Family::Everything: return "everything";
  }
  return "?";
}

Problem degenerateProblem(Family family, std::mt19937& rng, int n_min, int n_max) {
  RandomHlspOptions o;
  o.n = uniformInt(rng, n_min, n_max);
  const int levels = uniformInt(rng, 2, std::min(5, 1 + o.n / 2));
  for (int k = 0; k < levels; ++k) {
    RandomLevelSpec s;
    s.rows = uniformInt(rng, 1, std::max(2, o.n / 2));
    s.rank_free = uniformInt(rng, 0, s.rows);
    s.rank_linked = k == 0 ? 0 : uniformInt(rng, 0, s.rows);
    if (family == Family::LinkedLevels || family == Family::Everything) {
      if (k > 0 && uniformInt(rng, 0, 1) == 0) {
        s.rank_free = 0;
        s.rank_linked = uniformInt(rng, 1, s.rows);
      }
    }
    if (k == 0) s.rank_free = std::max(1, s.rank_free);
    if (s.rank_free == 0) s.rank_linked = std::max(1, s.rank_linked);
    o.levels.push_back(s);
  }
  o.inequality_fraction = uniform(rng, 0.0, 0.8);
  o.two_sided_fraction = 0.4;
  o.activity = uniform(rng, 0.3, 0.9);
  o.conflict_noise = family == Family::LinkedLevels ? uniform(rng, 0.1, 1.0) : uniform(rng, 0.0, 0.5);
  o.bounds_level_vars = uniformInt(rng, 0, 2) == 0 ? uniformInt(rng, 1, o.n) : 0;
  Problem p = randomHlsp(o, rng);
  const int levels_now = static_cast<int>(p.levels.size());
  const bool all = family == Family::Everything;
  auto randomLevel = [&](int from) { return uniformInt(rng, from, levels_now - 1); };

  if (family == Family::DuplicatedRows || all) {
    const int copies = uniformInt(rng, 1, 4);
    for (int c = 0; c < copies; ++c) {
      Level& L = p.levels[randomLevel(0)];
      if (L.rows() == 0) continue;
      const int i = uniformInt(rng, 0, L.rows() - 1);
      const Level copy = L;
      duplicateRow(L, copy, i, 0.0);
    }
  }
  if (family == Family::DuplicatedAcross || all) {
    const int copies = uniformInt(rng, 1, 4);
    for (int c = 0; c < copies; ++c) {
      const int from = randomLevel(0);
      if (from == levels_now - 1 || p.levels[from].rows() == 0) continue;
      const int to = randomLevel(from + 1);
      const int i = uniformInt(rng, 0, p.levels[from].rows() - 1);
      const double shift = uniformInt(rng, 0, 1) == 0 ? 0.0 : uniform(rng, -0.5, 0.5);
      const Level copy = p.levels[from];
      duplicateRow(p.levels[to], copy, i, shift);
    }
  }
  if (family == Family::ZeroRows || all) {
    const int zeros = uniformInt(rng, 1, 4);
    for (int c = 0; c < zeros; ++c) {
      Level& L = p.levels[randomLevel(0)];
      const Eigen::RowVectorXd zero = Eigen::RowVectorXd::Zero(p.n);
      switch (uniformInt(rng, 0, 4)) {
        case 0: L.addRow(zero, 0.0, 0.0); break;     // satisfied equality
        case 1: L.addRow(zero, 1.0, 1.0); break;     // unsatisfiable equality (violation 1 whatever u)
        case 2: L.addRow(zero, -kInf, -0.5); break;  // unsatisfiable upper bound
        case 3: L.addRow(zero, -1.0, 1.0); break;    // satisfied two-sided
        default: L.addRow(zero, 0.0, kInf); break;   // satisfied at its bound
      }
    }
  }
  if (family == Family::ConflictingEqs || all) {
    const int conflicts = uniformInt(rng, 1, 3);
    for (int c = 0; c < conflicts; ++c) {
      Level& L = p.levels[randomLevel(0)];
      Eigen::RowVectorXd a = Eigen::RowVectorXd::Zero(p.n);
      for (int j = 0; j < p.n; ++j) a[j] = uniform(rng, -1, 1);
      a.normalize();
      const double t = uniform(rng, -1, 1);
      L.addRow(a, t, t);
      L.addRow(a, t + 1.0, t + 1.0);  // the same row, another target
      if (uniformInt(rng, 0, 1) == 0) L.addRow(2.0 * a, 2.0 * t - 0.5, 2.0 * t - 0.5);  // scaled copy, a third target
    }
  }
  if (family == Family::InfeasibleFirst || all) {
    Level& L = p.levels[0];
    Eigen::RowVectorXd a = Eigen::RowVectorXd::Zero(p.n);
    for (int j = 0; j < p.n; ++j) a[j] = uniform(rng, -1, 1);
    a.normalize();
    const double t = uniform(rng, -1, 1);
    L.addRow(a, t + 0.5, kInf);   // a u >= t + 0.5
    L.addRow(a, -kInf, t - 0.5);  // a u <= t - 0.5: contradicts the row above
    if (uniformInt(rng, 0, 1) == 0) {
      const int j = uniformInt(rng, 0, p.n - 1);
      Eigen::RowVectorXd e = Eigen::RowVectorXd::Zero(p.n);
      e[j] = 1.0;
      L.addRow(e, 2.0, 2.0);    // u_j = 2 and u_j = -2
      L.addRow(e, -2.0, -2.0);
    }
  }
  return p;
}

void degenerateFamily(Family family, int count, std::uint32_t base_seed) {
  FailureLog log(familyName(family));
  FailureLog small_log(std::string(familyName(family)) + " (small, vs brute force)");
  HcodSolver hcod;       // cold solves
  HcodSolver warm;       // time warm start kept across the (unrelated) problems of the family
  CascadeSolver cascade;
  for (int c = 0; c < count; ++c) {
    const std::uint32_t seed = base_seed + c;
    std::mt19937 rng(seed);
    const Problem p = degenerateProblem(family, rng, 4, 24);
    if (std::getenv("HQP_TRACE_SEEDS")) std::fprintf(stderr, "TRACE seed %u\n", seed);
    ++log.cases;
    hcod.reset();
    const Result& r = hcod.solve(p);
    if (const std::string why = certify(p, r); !why.empty()) { log.fail(seed, why); continue; }
    const Result& rw = warm.solve(p);
    if (const std::string why = certify(p, rw); !why.empty()) { log.fail(seed, "warm: " + why); continue; }
    const Result& ref = cascade.solve(p);
    if (ref.status == Status::Optimal) {
      const ViolationComparison cmp = compareViolations(p, r.w, ref.w);
      if (!cmp.agree) { log.fail(seed, "violations differ from the cascade: " + cmp.message); continue; }
      const double dx = relativeDistance(r.u, ref.u);
      if (dx > 1e-6) { log.fail(seed, "x differs from the cascade by " + std::to_string(dx)); continue; }
    }
    if (relativeDistance(r.u, rw.u) > 1e-7) log.fail(seed, "warm and cold x differ");
  }
  // Small members of the family, against the exact enumeration.
  for (int c = 0; c < count / 2; ++c) {
    const std::uint32_t seed = base_seed + 100000 + c;
    std::mt19937 rng(seed);
    Problem p = degenerateProblem(family, rng, 2, 4);
    while (inequalityRows(p) > 9) p = degenerateProblem(family, rng, 2, 4);  // keeps the enumeration small
    if (std::getenv("HQP_TRACE_SEEDS")) std::fprintf(stderr, "TRACE small seed %u\n", seed);
    const BruteForceResult bf = bruteForceSolve(p);
    ASSERT_TRUE(bf.ok) << bf.message;
    ++small_log.cases;
    hcod.reset();
    const Result& r = hcod.solve(p);
    if (const std::string why = certify(p, r); !why.empty()) { small_log.fail(seed, why); continue; }
    const ViolationComparison cmp = compareViolations(p, r.w, bf.w);
    if (!cmp.agree) { small_log.fail(seed, "violations differ from brute force: " + cmp.message); continue; }
    const double dx = relativeDistance(r.u, bf.u);
    if (dx > 1e-6) small_log.fail(seed, "x differs from brute force by " + std::to_string(dx));
  }
  log.expectNone();
  small_log.expectNone();
}

TEST(HcodDegenerate, ExactLinearDependenciesBetweenLevels) { degenerateFamily(Family::LinkedLevels, 200, 40000); }
TEST(HcodDegenerate, DuplicatedRows) { degenerateFamily(Family::DuplicatedRows, 200, 41000); }
TEST(HcodDegenerate, RowsDuplicatedAcrossLevels) { degenerateFamily(Family::DuplicatedAcross, 200, 42000); }
TEST(HcodDegenerate, ZeroRows) { degenerateFamily(Family::ZeroRows, 200, 43000); }
TEST(HcodDegenerate, ConflictingEqualities) { degenerateFamily(Family::ConflictingEqs, 200, 44000); }
TEST(HcodDegenerate, InfeasibleFirstLevel) { degenerateFamily(Family::InfeasibleFirst, 200, 45000); }
TEST(HcodDegenerate, AllDegeneraciesTogether) { degenerateFamily(Family::Everything, 300, 46000); }

// SOTH-style profiles (generateRandomProfile): random layouts, some levels
// entirely dependent on higher ones, strong conflicts; every one solved.
TEST(HcodDegenerate, SothStyleRandomProfiles) {
  FailureLog log("soth-profiles");
  HcodSolver hcod;
  for (int c = 0; c < 300; ++c) {
    const std::uint32_t seed = 50000 + c;
    std::mt19937 rng(seed);
    RandomHlspOptions o = randomLayout(rng, 4, 30, uniformInt(rng, 0, 3) == 0, 6);
    o.conflict_noise = uniform(rng, 0.0, 1.0);
    o.activity = uniform(rng, 0.2, 1.0);
    if (uniformInt(rng, 0, 1) == 0) o.bounds_level_vars = uniformInt(rng, 1, o.n);
    const Problem p = randomHlsp(o, rng);
    ++log.cases;
    hcod.reset();
    const Result& r = hcod.solve(p);
    if (const std::string why = certify(p, r); !why.empty()) log.fail(seed, why);
  }
  log.expectNone();
}

}  // namespace
}  // namespace hqp::test
