// Compact-WY products of Householder reflections: H_0 H_1 ... H_{r-1} =
// I - V T V^T (V unit lower trapezoidal, one reflection per column, T upper
// triangular), so that a sequence of reflections is applied to a matrix as
// two matrix products instead of r rank-one updates. No allocation.
#pragma once

#include <Eigen/Core>

#include "small_products.hpp"

namespace hqp::detail {

/// From this many reflections on, the compact-WY code below uses matrix products (V^T V,
/// X V T) instead of one matrix-vector product or axpy per reflection.
inline constexpr int kBlockReflectorGemmFrom = 48;

/// T of the compact WY form of the r reflections in V's columns (LAPACK larft, forward):
/// T(0:i, i) = -tau_i T(0:i, 0:i) V(:, 0:i)^T v_i, column after column.
inline void blockReflectorFactor(const Eigen::Ref<const Eigen::MatrixXd>& V, const double* tau, int r,
                                 Eigen::Ref<Eigen::MatrixXd> T) {
  if (r >= kBlockReflectorGemmFrom) {
    // All the products V(:, 0:i)^T v_i at once (the upper triangle of V^T V, one matrix
    // product, kept in T's strictly upper part), then each column is multiplied in place by
    // the part of T already formed, by columns (contiguous axpys). For r = 185 (the 200-row
    // level of hqp-bench's scale-200 case) the loop below took 600 us, this 236 us (same
    // inputs; 99 and 47 us for r = 100). Below the threshold both take the same time.
    auto G = T.topLeftCorner(r, r);
    G.triangularView<Eigen::Upper>() = V.leftCols(r).transpose() * V.leftCols(r);
    for (int i = 0; i < r; ++i) {
      auto t = T.col(i).head(i);
      for (int j = 0; j < i; ++j) {
        const double tj = -tau[i] * t[j];
        t.head(j) += tj * T.col(j).head(j);
        t[j] = T(j, j) * tj;
      }
      T(i, i) = tau[i];
    }
    return;
  }
  for (int i = 0; i < r; ++i) {
    T(i, i) = tau[i];
    if (i == 0) continue;
    auto t = T.col(i).head(i);
    t.noalias() = -tau[i] * (V.leftCols(i).transpose() * V.col(i));
    for (int a = 0; a < i; ++a) t[a] = T.row(a).segment(a, i - a).dot(t.segment(a, i - a));
  }
}

/// X <- X H_0 ... H_{r-1} = X - (X V) T V^T as three matrix products (one of them
/// triangular), with scratch XV and XVT (rows(X) x r each).
template <typename XType>
void applyBlockReflectorByProducts(XType&& X, const Eigen::Ref<const Eigen::MatrixXd>& V,
                                   const Eigen::Ref<const Eigen::MatrixXd>& T, Eigen::Ref<Eigen::MatrixXd> XV,
                                   Eigen::Ref<Eigen::MatrixXd> XVT) {
  XV.noalias() = X * V;
  XVT.noalias() = XV * T.triangularView<Eigen::Upper>();
  X.noalias() -= XVT * V.transpose();
}

/// X <- X H_0 ... H_{r-1} = X - (X V) T V^T, with scratch XV and XVT (rows(X) x r each).
template <typename XType>
void applyBlockReflectorOnTheRight(XType&& X, const Eigen::Ref<const Eigen::MatrixXd>& V,
                                   const Eigen::Ref<const Eigen::MatrixXd>& T, Eigen::Ref<Eigen::MatrixXd> XV,
                                   Eigen::Ref<Eigen::MatrixXd> XVT) {
  const int r = static_cast<int>(V.cols());
  if (r >= kBlockReflectorGemmFrom) {
    // XV T by one triangular product: the column-by-column update in place (below) took
    // 302 us of 690 for X 200 x 185 (r = 185), the product 108 us (same inputs).
    applyBlockReflectorByProducts(X, V, T, XV, XVT);
    return;
  }
  // Few reflections (a task's rows): hand-written products, see small_products.hpp.
  const bool small = kHaveSmallProducts && r <= kSmallProductColumns && X.innerStride() == 1;
  const int rows = static_cast<int>(X.rows()), nf = static_cast<int>(X.cols());
  if (small) {
    smallProduct(X.data(), static_cast<int>(X.outerStride()), rows, nf, V.data(), static_cast<int>(V.outerStride()),
                 r, XV.data(), static_cast<int>(XV.outerStride()));
  } else {
    XV.noalias() = X * V;
  }
  for (int j = r - 1; j >= 0; --j) {  // XV <- XV T in place (T upper triangular)
    XV.col(j) *= T(j, j);
    for (int q = 0; q < j; ++q) XV.col(j) += T(q, j) * XV.col(q);
  }
  if (small) {
    smallSubtractProductTransposed(X.data(), static_cast<int>(X.outerStride()), rows, nf, XV.data(),
                                   static_cast<int>(XV.outerStride()), V.data(), static_cast<int>(V.outerStride()), r);
  } else {
    X.noalias() -= XV * V.transpose();
  }
}

}  // namespace hqp::detail
