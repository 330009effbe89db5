// Lexicographic-optimality certificate that trusts no solver. Given a problem
// and a point u, level k is optimal when u minimises level k's violation with
// every higher level held at its own violation at u (paper eq. 33-36). Its KKT
// conditions: multipliers lambda_j of the higher levels' rows with
//   A_k^T w_k + sum_{j<k} A_j^T lambda_j = 0            (stationarity, cf. eq. 37-39)
// where w_k is level k's signed slack at u, and for a higher level's row
//   - an equality, or a row violated at u (frozen as an equality, eq. 36): any sign;
//   - an inequality held at its upper bound: lambda >= 0; at its lower bound: lambda <= 0;
//   - a row strictly inside its bounds: lambda = 0.
// The multipliers are found by sign-constrained least squares; the residual
// norm, relative to 1 + ||A_k^T w_k||, must be below the tolerance.
// With check_minimum_norm, the implicit last level "u = 0" (gradient u) is
// certified the same way: u is then the minimum-norm lexicographic optimum.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "hqp/problem.hpp"

namespace hqp::test {

struct KktOptions {
  double tolerance = 1e-6;         ///< pass when residual <= tolerance * (1 + ||A_k^T w_k||)
  double active_tolerance = 1e-7;  ///< a row is at a bound within active_tolerance * (1 + |bound|)
  bool check_minimum_norm = false;
};

struct KktLevelReport {
  int level = 0;               ///< problem.levels.size() for the minimum-norm check
  double residual = 0;         ///< min over sign-feasible multipliers of the stationarity residual norm
  double scale = 1;            ///< 1 + ||A_k^T w_k|| (1 + ||u|| for the minimum-norm check)
  double relative = 0;         ///< residual / scale
  double violation = 0;        ///< ||w_k|| at u
  int held_rows = 0;           ///< higher levels' rows at a bound (or frozen) at u
  /// false: the multiplier search stopped at its iteration cap and the residual
  /// is only an upper bound (still a pass below the tolerance; a failure is then
  /// inconclusive, and the summary says so)
  bool converged = true;
  bool pass = true;
};

struct KktReport {
  bool pass = true;
  int worst_level = -1;
  double worst = 0;  ///< largest relative residual
  std::vector<KktLevelReport> levels;
  std::string summary() const;  ///< one line per level, for test failure messages
};

KktReport checkKkt(const Problem& problem, const Eigen::Ref<const Eigen::VectorXd>& u, const KktOptions& options = {});

/// A row of a higher level that the certificate holds at u: side 0 when it is
/// an equality or frozen (violated at u, any multiplier sign), +1 / -1 when it
/// is at its upper / lower bound (multiplier >= 0 / <= 0).
struct HeldRow {
  int level = 0, row = 0;
  int side = 0;
};

/// The rows of levels 0..last-1 that checkKkt holds at u when it certifies
/// level `last`, in priority order.
std::vector<HeldRow> heldRows(const Problem& problem, const Eigen::Ref<const Eigen::VectorXd>& u, int last,
                              const KktOptions& options = {});

/// Violation of every row at u: a_i u - clamp(a_i u, lb_i, ub_i) (signed, as Result::w).
std::vector<Eigen::VectorXd> slacksAt(const Problem& problem, const Eigen::Ref<const Eigen::VectorXd>& u);

/// Spec rule (hlsp-format.md, "Examples"): two solutions agree when every row's
/// violation |w| agrees within tolerance * (1 + |bounds|), |bounds| the largest
/// finite |lb|, |ub| of the row. Reports the first disagreement.
struct ViolationComparison {
  bool agree = true;
  int level = -1, row = -1;
  double first = 0, second = 0, allowed = 0;
  std::string message;  ///< empty when they agree
};

ViolationComparison compareViolations(const Problem& problem, const std::vector<Eigen::VectorXd>& w_first,
                                      const std::vector<Eigen::VectorXd>& w_second, double tolerance = 1e-6);
ViolationComparison compareViolations(const Problem& problem, const Eigen::Ref<const Eigen::VectorXd>& u_first,
                                      const Eigen::Ref<const Eigen::VectorXd>& u_second, double tolerance = 1e-6);

}  // namespace hqp::test
