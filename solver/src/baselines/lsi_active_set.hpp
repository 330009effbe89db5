// One least-squares problem with inequality constraints (LSI) of the cascade,
// paper eq. (33)-(35), solved from scratch by a dense primal active-set method
// that refactorises (SVD) at every iteration. Internal to src/baselines/.
//
//   min_{u,w} ||w||^2   s.t.  lb <= A u - w <= ub      (objective rows, 34)
//                             lo <= C u <= hi          (hard rows, 35: higher levels frozen, 36)
#pragma once

#include <Eigen/Core>
#include <vector>

namespace hqp::baselines {

struct LsiSettings {
  double rank_threshold = 1e-9;         ///< singular values <= this * max(1, scale) are zero
  double feasibility_tolerance = 1e-9;  ///< a row blocks only past bound + this * (1 + |bound|)
  double multiplier_tolerance = 1e-9;   ///< wrong-sign multipliers smaller than this * (1 + |w|_inf) are accepted
};

/// State of one row in the working set.
enum class RowState : signed char { Inactive = 2, Lower = -1, Equality = 0, Upper = 1 };

struct LsiOutcome {
  bool converged = false;  ///< false: the iteration budget ran out (u is still feasible for the hard rows)
  int iterations = 0;      ///< EQP solves (one per active-set iteration)
  std::vector<RowState> objective_state;  ///< final working set of the objective rows
  std::vector<RowState> hard_state;       ///< final working set of the hard rows
};

/// Solves the LSI from u (must satisfy the hard rows), in place. Each
/// iteration solves the equality-constrained LS of the working set (eq. 40-43)
/// through an SVD of the active hard rows, takes the step up to the first
/// blocking row (smallest index among ties), or, at a full step, checks the
/// multipliers (eq. 37-39: lambda = w on objective rows) and drops a wrong-sign
/// row. After repeated zero-length steps it switches to smallest-index
/// (Bland-like) choices everywhere to prevent cycling.
LsiOutcome solveLsi(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& lb,
                    const Eigen::Ref<const Eigen::VectorXd>& ub, const Eigen::Ref<const Eigen::MatrixXd>& C,
                    const Eigen::Ref<const Eigen::VectorXd>& lo, const Eigen::Ref<const Eigen::VectorXd>& hi,
                    const LsiSettings& settings, int max_iterations, Eigen::Ref<Eigen::VectorXd> u);

}  // namespace hqp::baselines
