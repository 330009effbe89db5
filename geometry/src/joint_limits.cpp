#include "hqp/geometry/joint_limits.hpp"

#include <algorithm>
#include <cmath>

namespace hqp::geometry {

void jointLimitBounds(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const JointLimitParams& params, std::vector<BoundRow>& rows) {
  rows.clear();
  const double gain = params.k / params.dt;
  for (const Joint& j : model.joints) {
    if (j.type == JointType::kFreeFlyer) continue;
    const double v_max = params.velocity_limits ? j.v_max : 1e300;
    double lb = -v_max, ub = v_max;
    if (!j.continuous) {
      lb = std::max(lb, gain * (j.q_min - q[j.idx_q]));
      ub = std::min(ub, gain * (j.q_max - q[j.idx_q]));
    }
    if (lb > ub) {  // outside the range and farther than v_max dt / k: come back at v_max
      if (q[j.idx_q] > j.q_max) lb = ub = -v_max;
      else lb = ub = v_max;
    }
    rows.push_back({j.idx_v, lb, ub});
  }
}

void fillDenseBounds(const std::vector<BoundRow>& rows, Eigen::Ref<Eigen::MatrixXd> A,
                     Eigen::Ref<Eigen::VectorXd> lb, Eigen::Ref<Eigen::VectorXd> ub) {
  A.setZero();
  for (size_t r = 0; r < rows.size(); ++r) {
    A(static_cast<Eigen::Index>(r), rows[r].col) = 1.0;
    lb[static_cast<Eigen::Index>(r)] = rows[r].lb;
    ub[static_cast<Eigen::Index>(r)] = rows[r].ub;
  }
}

}  // namespace hqp::geometry
