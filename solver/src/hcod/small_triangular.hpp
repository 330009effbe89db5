// Triangular solves with a block's L (lower triangular, column-major) for the
// search's targets (eq. 31) and multipliers (eq. 39). Most blocks are small (a
// level's pre block holds a few hard rows): up to kSmallTriangular rows the
// plain loops below beat Eigen's blocked solver, whose set-up costs more than
// the flops there (r = 1, 2, 3: 9, 11, 15-22 ns against 3, 4-5, 7-10 ns on
// the AVX-512 machine); from r = 6 on Eigen's is as fast or faster.
#pragma once

#include <Eigen/Core>

namespace hqp::detail {

constexpr int kSmallTriangular = 4;

/// x := L^{-1} x for the r x r lower triangle of L.
template <typename Matrix, typename Vector>
inline void solveLowerInPlace(const Matrix& L, int r, Vector&& x) {
  if (r > kSmallTriangular) {
    L.topLeftCorner(r, r).template triangularView<Eigen::Lower>().solveInPlace(x);
    return;
  }
  for (int i = 0; i < r; ++i) {
    const double xi = x[i] / L(i, i);
    x[i] = xi;
    for (int j = i + 1; j < r; ++j) x[j] -= xi * L(j, i);
  }
}

/// x := L^{-T} x for the r x r lower triangle of L.
template <typename Matrix, typename Vector>
inline void solveLowerTransposedInPlace(const Matrix& L, int r, Vector&& x) {
  if (r > kSmallTriangular) {
    L.topLeftCorner(r, r).transpose().template triangularView<Eigen::Upper>().solveInPlace(x);
    return;
  }
  for (int i = r - 1; i >= 0; --i) {
    double s = x[i];
    for (int j = i + 1; j < r; ++j) s -= L(j, i) * x[j];
    x[i] = s / L(i, i);
  }
}

}  // namespace hqp::detail
