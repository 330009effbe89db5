// Triangular solves with a block's L (lower triangular, column-major) for the
// search's targets (eq. 31) and multipliers (eq. 39). Most blocks are small (a
// level's pre block holds a few hard rows): up to kSmallTriangular rows the
// plain loops below beat Eigen's blocked solver, whose set-up costs more than
// the flops there (r = 1, 2, 3: 9, 11, 15-22 ns against 3, 4-5, 7-10 ns on
// the AVX-512 machine). Above them, up to kMediumTriangular rows, the solves are a chain of one
// row after the other (latency, not flops): the diagonal's inverses are taken first (independent
// divisions) so that each row of the chain costs a multiplication and one FMA of the next row,
// and L^{-T} is solved right-looking (x_j known: x_i -= L(j, i) x_j for every i < j, off the
// chain) instead of Eigen's dot per row; the chain's next entry is updated first and kept in a
// register (not stored and loaded back). L^T x: r = 8, 20, 40, 64: 45, 189, 440, 777 ns (Eigen)
// against 22, 71, 195, 433 ns; L x: 59, 158, 320, 517 against 34, 111, 245, 435 ns.
#pragma once

#include <Eigen/Core>

namespace hqp::detail {

constexpr int kSmallTriangular = 4;
constexpr int kMediumTriangular = 64;

/// x := L^{-1} x for the r x r lower triangle of L.
template <typename Matrix, typename Vector>
inline void solveLowerInPlace(const Matrix& L, int r, Vector&& x) {
  if (r > kMediumTriangular) {
    L.topLeftCorner(r, r).template triangularView<Eigen::Lower>().solveInPlace(x);
    return;
  }
  if (r > kSmallTriangular) {
    double inv[kMediumTriangular];
    for (int i = 0; i < r; ++i) inv[i] = 1.0 / L(i, i);
    // The next row's entry is updated first, in a register (the chain); the others after it.
    double next = x[0];
    for (int i = 0; i < r; ++i) {
      const double xi = next * inv[i];
      x[i] = xi;
      if (i + 1 == r) break;
      next = x[i + 1] - xi * L(i + 1, i);
      for (int j = i + 2; j < r; ++j) x[j] -= xi * L(j, i);
    }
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
  if (r > kMediumTriangular) {
    L.topLeftCorner(r, r).transpose().template triangularView<Eigen::Upper>().solveInPlace(x);
    return;
  }
  if (r > kSmallTriangular) {
    double inv[kMediumTriangular];
    for (int i = 0; i < r; ++i) inv[i] = 1.0 / L(i, i);
    double next = x[r - 1];
    for (int j = r - 1; j >= 0; --j) {
      const double xj = next * inv[j];
      x[j] = xj;
      if (j == 0) break;
      next = x[j - 1] - L(j, j - 1) * xj;
      for (int i = 0; i < j - 1; ++i) x[i] -= L(j, i) * xj;
    }
    return;
  }
  for (int i = r - 1; i >= 0; --i) {
    double s = x[i];
    for (int j = i + 1; j < r; ++j) s -= L(j, i) * x[j];
    x[i] = s / L(i, i);
  }
}

}  // namespace hqp::detail
