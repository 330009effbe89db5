// The cascade of LSIs, paper eq. (33)-(36), each level solved from scratch.
// Level k minimises ||w_k||^2 subject to lb_k <= A_k u - w_k <= ub_k (33)-(34)
// and to every higher level j < k held with its optimal slack w_j* frozen:
// lb_j + w_j* <= A_j u <= ub_j + w_j* (35)-(36). A row with w_j* != 0 can only
// sit at lb_j + w_j* (or ub_j + w_j*) at any optimum of level j, so it is frozen
// as an equality there. An implicit last level "u = 0" (identity rows) picks
// the minimum-norm point among the lexicographic optima.
//
// "From scratch": every level starts with an empty working set of inequality
// rows (only equality rows active) and refactorises at every iteration; the
// only thing carried from level k-1 is its optimum, the feasible starting
// point that the hard rows (35) require. Nothing is carried across calls.
#include <chrono>
#include <cmath>
#include <sstream>

#include "baseline_common.hpp"
#include "hqp/baselines.hpp"
#include "lsi_active_set.hpp"

namespace hqp {

namespace {

/// Appends the rows of `level`, frozen at slacks w (eq. 36), to the hard rows (C, lo, hi).
void freezeLevel(const Level& level, const Eigen::VectorXd& w, double tolerance, Eigen::MatrixXd& C,
                 Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
  const Eigen::Index m0 = C.rows(), m = level.rows();
  C.conservativeResize(m0 + m, level.A.cols());
  lo.conservativeResize(m0 + m);
  hi.conservativeResize(m0 + m);
  for (Eigen::Index i = 0; i < m; ++i) {
    C.row(m0 + i) = level.A.row(i);
    double l = level.lb[i] + w[i], h = level.ub[i] + w[i];
    if (w[i] > tolerance * (1.0 + std::abs(level.ub[i]))) l = h;        // held at ub + w*
    else if (w[i] < -tolerance * (1.0 + std::abs(level.lb[i]))) h = l;  // held at lb + w*
    lo[m0 + i] = l;
    hi[m0 + i] = h;
  }
}

/// a_i u - clamp(a_i u, lb_i, ub_i) for every row of one level (as computeSlacks).
Eigen::VectorXd levelSlacks(const Level& level, const Eigen::VectorXd& u) {
  const Eigen::VectorXd v = level.A * u;
  return v - v.cwiseMax(level.lb).cwiseMin(level.ub);
}

/// Rows at a bound at u (equalities, violated rows, inequalities within tolerance of a side).
std::vector<ActiveRow> activeRows(const Level& level, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                                  double tolerance) {
  auto near = [&](double v, double bound) {  // never true for an infinite bound
    return std::isfinite(bound) && std::abs(v - bound) <= tolerance * (1.0 + std::abs(bound));
  };
  std::vector<ActiveRow> rows;
  for (int i = 0; i < level.rows(); ++i) {
    const double v = level.A.row(i).dot(u);
    if (level.isEquality(i)) rows.push_back({i, BoundSide::Equality});
    else if (w[i] > 0 || near(v, level.ub[i])) rows.push_back({i, BoundSide::Upper});
    else if (w[i] < 0 || near(v, level.lb[i])) rows.push_back({i, BoundSide::Lower});
  }
  return rows;
}

}  // namespace

const Result& CascadeSolver::solve(const Problem& problem) {
  if (!baselines::prepare(problem, result_)) return result_;
  const auto start = std::chrono::steady_clock::now();

  const int n = problem.n;
  const int p = static_cast<int>(problem.levels.size());
  const int budget = options_.max_iterations > 0 ? options_.max_iterations : 10 * (problem.totalRows() + n) + 100;
  baselines::LsiSettings settings;
  settings.rank_threshold = options_.rank_threshold;
  settings.feasibility_tolerance = options_.feasibility_tolerance;
  settings.multiplier_tolerance = options_.multiplier_tolerance;

  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd C(0, n);  // hard rows: higher levels, frozen (35)-(36)
  Eigen::VectorXd lo(0), hi(0);
  int used = 0;
  result_.status = Status::Optimal;
  for (int k = 0; k <= p; ++k) {
    const bool min_norm_level = k == p;
    if (!min_norm_level && problem.levels[k].rows() == 0) continue;
    const Eigen::MatrixXd A = min_norm_level ? Eigen::MatrixXd::Identity(n, n) : problem.levels[k].A;
    const Eigen::VectorXd lb = min_norm_level ? Eigen::VectorXd::Zero(n) : problem.levels[k].lb;
    const Eigen::VectorXd ub = min_norm_level ? Eigen::VectorXd::Zero(n) : problem.levels[k].ub;
    const baselines::LsiOutcome out = baselines::solveLsi(A, lb, ub, C, lo, hi, settings, budget - used, u);
    used += out.iterations;
    if (!u.allFinite()) {
      result_.status = Status::NumericalError;
      result_.message = "a non-finite number appeared at level " + std::to_string(k);
      break;
    }
    if (!out.converged) {
      std::ostringstream os;
      os << "iteration cap (" << budget << ") reached while solving "
         << (min_norm_level ? std::string("the minimum-norm step") : "level " + std::to_string(k));
      result_.status = Status::MaxIterations;
      result_.message = os.str();
      break;
    }
    if (min_norm_level) break;
    const Eigen::VectorXd w_k = levelSlacks(problem.levels[k], u);
    freezeLevel(problem.levels[k], w_k, options_.feasibility_tolerance, C, lo, hi);
  }

  result_.timings.total_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  result_.u = u;
  result_.iterations = used;
  computeSlacks(problem, u, result_.w);
  const double activity_tolerance = 10.0 * std::max(1e-9, options_.feasibility_tolerance);
  result_.active.resize(p);
  for (int k = 0; k < p; ++k) result_.active[k] = activeRows(problem.levels[k], u, result_.w[k], activity_tolerance);
  return result_;
}

}  // namespace hqp
