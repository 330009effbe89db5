// Compact-WY products of Householder reflections: H_0 H_1 ... H_{r-1} =
// I - V T V^T (V unit lower trapezoidal, one reflection per column, T upper
// triangular), so that a sequence of reflections is applied to a matrix as
// two matrix products instead of r rank-one updates. No allocation.
#pragma once

#include <Eigen/Core>

namespace hqp::detail {

/// T of the compact WY form of the r reflections in V's columns (LAPACK larft, forward).
inline void blockReflectorFactor(const Eigen::Ref<const Eigen::MatrixXd>& V, const double* tau, int r,
                                 Eigen::Ref<Eigen::MatrixXd> T) {
  for (int i = 0; i < r; ++i) {
    T(i, i) = tau[i];
    if (i == 0) continue;
    auto t = T.col(i).head(i);  // T(0:i, i) = -tau_i T(0:i, 0:i) V(:, 0:i)^T v_i
    t.noalias() = -tau[i] * (V.leftCols(i).transpose() * V.col(i));
    for (int a = 0; a < i; ++a) t[a] = T.row(a).segment(a, i - a).dot(t.segment(a, i - a));
  }
}

/// X <- X H_0 ... H_{r-1} = X - (X V) T V^T, with scratch XV (rows(X) x r).
template <typename XType>
void applyBlockReflectorOnTheRight(XType&& X, const Eigen::Ref<const Eigen::MatrixXd>& V,
                                   const Eigen::Ref<const Eigen::MatrixXd>& T, Eigen::Ref<Eigen::MatrixXd> XV) {
  const int r = static_cast<int>(V.cols());
  XV.noalias() = X * V;
  for (int j = r - 1; j >= 0; --j) {  // XV <- XV T in place (T upper triangular)
    XV.col(j) *= T(j, j);
    for (int q = 0; q < j; ++q) XV.col(j) += T(q, j) * XV.col(q);
  }
  X.noalias() -= XV * V.transpose();
}

}  // namespace hqp::detail
