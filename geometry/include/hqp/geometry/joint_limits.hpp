#pragma once
// Joint-limit inequalities as simple bounds on the velocity u (one non-zero per row).

#include <Eigen/Core>
#include <vector>

#include "hqp/geometry/model.hpp"

namespace hqp::geometry {

/// lb <= u[col] <= ub.
struct BoundRow {
  int col = 0;
  double lb = 0.0, ub = 0.0;
};

struct JointLimitParams {
  double dt = 0.001;         ///< control period, seconds
  double k = 0.5;            ///< position gain in (0, 1]: the fraction of the gap closed per dt
  bool velocity_limits = true;  ///< intersect with -v_max <= u <= v_max
};

/// One row per actuated 1-dof joint (the free-flyer is skipped):
///   max(k (q_min - q)/dt, -v_max) <= u <= min(k (q_max - q)/dt, v_max).
/// Unbounded joints only get the velocity bounds. When q is outside its range so that the two
/// bounds cross, the row asks to return at the velocity limit (lb = ub = the bound toward the
/// range). Clears and fills `rows` (reserve to avoid allocation).
void jointLimitBounds(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const JointLimitParams& params, std::vector<BoundRow>& rows);

/// Dense form: A (rows.size() x nv) has one 1 per row, lb <= A u <= ub.
void fillDenseBounds(const std::vector<BoundRow>& rows, Eigen::Ref<Eigen::MatrixXd> A,
                     Eigen::Ref<Eigen::VectorXd> lb, Eigen::Ref<Eigen::VectorXd> ub);

}  // namespace hqp::geometry
