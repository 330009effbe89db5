// What a solve returns. Every solver of this library (HCOD and baselines)
// fills the same structure, so tests and tools compare them directly.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hqp {

enum class Status {
  Optimal,        ///< lexicographic optimum found (KKT conditions hold at every level)
  MaxIterations,  ///< iteration cap reached; u is feasible for the levels solved so far
  InvalidInput,   ///< problem refused by validate(); message says where
  Unsupported,    ///< the method cannot solve this kind of problem (e.g. SVD recursion with inequalities)
  NumericalError, ///< a non-finite number appeared during the solve
};

const char* toString(Status s);  ///< "optimal", "max_iterations", "invalid_input", ...

/// Which side of a row is held.
enum class BoundSide : signed char { Lower = -1, Equality = 0, Upper = 1 };

struct ActiveRow {
  int row = 0;  ///< index of the row in its level
  BoundSide side = BoundSide::Equality;
};

/// Time split of one solve, in microseconds. The split (every field but total_us) is measured
/// only with SolverOptions::time_breakdown (it reads the clock around every update); else 0.
struct SolveTimings {
  double total_us = 0;
  double decomposition_us = 0;  ///< building/updating factorizations
  double active_search_us = 0;  ///< steps, blocking tests, multipliers
  double warm_start_us = 0;     ///< applying the previous active set / step
};

/// What the time warm start (paper Sec. XI) did in a solve of the HCOD solver.
enum class WarmStart : signed char {
  Cold,               ///< no remembered active set (first solve, reset, layout change, option off, equality-only)
  CertifiedImplicit,  ///< the remembered set was optimal, certified on an implicit basis (no search)
  CertifiedExplicit,  ///< the remembered set was optimal, certified on the explicit HCOD (it holds a conflict)
  Searched,           ///< the remembered set was not optimal: the search went on from it
};

struct Result {
  Status status = Status::Optimal;
  std::string message;
  Eigen::VectorXd u;
  /// Per level, per row: a_i u - clamp(a_i u, lb_i, ub_i).
  std::vector<Eigen::VectorXd> w;
  /// Per level: the rows held at a bound at the optimum (equalities included).
  std::vector<std::vector<ActiveRow>> active;
  /// lambda[k]: Lagrange multipliers of level k's problem for the rows of
  /// levels 0..k, concatenated level after level (size = rows of levels 0..k).
  /// Sign convention: stationarity  sum_j A_j^T lambda_j = 0, with
  /// lambda_i >= 0 for a row held at its upper bound and <= 0 at its lower
  /// bound (for level k's own rows lambda = w). Inactive rows have 0.
  /// The sign rule holds at the first level below a row's own that needs it;
  /// a row needed by an intermediate level acts as an equality further down,
  /// where its multiplier may take either sign (lexicographic rule).
  /// Filled by the HCOD solver; baselines may leave it empty.
  std::vector<Eigen::VectorXd> lambda;
  int iterations = 0;
  /// The active search's iterations per stage (HCOD solver; size levels + 1): stage k < levels
  /// solves level k (its rows in least squares, the higher levels' slacks frozen), stage
  /// `levels` is the minimum-norm stage (0 where it is not needed: equality stacks, a last level
  /// that fixes u). iterations minus their sum is the time warm start's replay of the previous
  /// active set. For diagnostics (which stage a path spends its iterations in).
  std::vector<int> stage_iterations;
  WarmStart warm_start = WarmStart::Cold;
  SolveTimings timings;
  double solve_us() const { return timings.total_us; }
};

/// Fills result.w from u (violation of every row), used by every solver.
void computeSlacks(const struct Problem& problem, const Eigen::VectorXd& u, std::vector<Eigen::VectorXd>& w);

}  // namespace hqp
