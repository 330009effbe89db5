// The two matrix products of a compact-WY application to Y (block_reflector.hpp) when the
// block has few reflections, and one reflection of Y's columns (a row's activation): XV = X V and X -= XV V^T, with X the n x nf slice of Y's columns
// that a block's factorisation reflects (n = 36, nf ~ 30, r = 3 or 6 for a task of the humanoid
// stacks). At these sizes Eigen's matrix product spends more on its blocking and packing than on
// the flops (36 x 27 by 27 x 6: 321 ns, and 290 ns for the update, on the AVX-512 machine).
// Here each packet of 8 rows of X is read once per column and multiplied by V's entries
// (broadcast), with the r columns of the result in registers; the last packet of rows is masked.
// Without AVX-512 the callers use Eigen's products (the plain loops there are for the tests).
#pragma once

#include <Eigen/Core>
#include <type_traits>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace hqp::detail {

/// Up to this many reflections the kernels below apply (their result columns sit in registers).
inline constexpr int kSmallProductColumns = 8;
/// Blocks of up to this many rows take smallRowsTimesColumns for their coordinates (Eigen's
/// product from there on: its blocking reuses each column of Y across many rows).
inline constexpr int kSmallRowsTimesColumnsUpTo = 8;

#if defined(__AVX512F__)
inline constexpr bool kHaveSmallProducts = true;

/// The first min(left, 8) lanes of a packet of 8 doubles (a block's last rows, a level's last rows).
inline __mmask8 rowMask(int left) {
  return left >= 8 ? static_cast<__mmask8>(0xFF) : static_cast<__mmask8>((1u << left) - 1u);
}

/// Lane q of the result: the sum of a[q]'s 8 entries (8 dot products' accumulators at once).
inline __m512d sumEachOf8(const __m512d* a) {
  const __m512d t0 = _mm512_add_pd(_mm512_unpacklo_pd(a[0], a[1]), _mm512_unpackhi_pd(a[0], a[1]));
  const __m512d t1 = _mm512_add_pd(_mm512_unpacklo_pd(a[2], a[3]), _mm512_unpackhi_pd(a[2], a[3]));
  const __m512d t2 = _mm512_add_pd(_mm512_unpacklo_pd(a[4], a[5]), _mm512_unpackhi_pd(a[4], a[5]));
  const __m512d t3 = _mm512_add_pd(_mm512_unpacklo_pd(a[6], a[7]), _mm512_unpackhi_pd(a[6], a[7]));
  const __m512d s01 = _mm512_add_pd(_mm512_shuffle_f64x2(t0, t1, _MM_SHUFFLE(2, 0, 2, 0)),
                                    _mm512_shuffle_f64x2(t0, t1, _MM_SHUFFLE(3, 1, 3, 1)));
  const __m512d s23 = _mm512_add_pd(_mm512_shuffle_f64x2(t2, t3, _MM_SHUFFLE(2, 0, 2, 0)),
                                    _mm512_shuffle_f64x2(t2, t3, _MM_SHUFFLE(3, 1, 3, 1)));
  return _mm512_add_pd(_mm512_shuffle_f64x2(s01, s23, _MM_SHUFFLE(2, 0, 2, 0)),
                       _mm512_shuffle_f64x2(s01, s23, _MM_SHUFFLE(3, 1, 3, 1)));
}

// R, the number of columns, is a template argument so that the R accumulators stay in registers
// (with a run-time count they live on the stack, and each FMA waits on a store).
template <int R>
inline void smallProductR(const double* X, int ldx, int rows, int nf, const double* V, int ldv, double* XV, int ldxv) {
  for (int i0 = 0; i0 < rows; i0 += 8) {
    const __mmask8 mask = rowMask(rows - i0);
    __m512d acc[R];
    for (int j = 0; j < R; ++j) acc[j] = _mm512_setzero_pd();
    for (int k = 0; k < nf; ++k) {
      const __m512d x = _mm512_maskz_loadu_pd(mask, X + static_cast<Eigen::Index>(k) * ldx + i0);
      for (int j = 0; j < R; ++j)
        acc[j] = _mm512_fmadd_pd(x, _mm512_set1_pd(V[k + static_cast<Eigen::Index>(j) * ldv]), acc[j]);
    }
    for (int j = 0; j < R; ++j) _mm512_mask_storeu_pd(XV + static_cast<Eigen::Index>(j) * ldxv + i0, mask, acc[j]);
  }
}

template <int R>
inline void smallSubtractR(double* X, int ldx, int rows, int nf, const double* XV, int ldxv, const double* V, int ldv) {
  for (int i0 = 0; i0 < rows; i0 += 8) {
    const __mmask8 mask = rowMask(rows - i0);
    __m512d xv[R];
    for (int j = 0; j < R; ++j) xv[j] = _mm512_maskz_loadu_pd(mask, XV + static_cast<Eigen::Index>(j) * ldxv + i0);
    for (int k = 0; k < nf; ++k) {
      double* col = X + static_cast<Eigen::Index>(k) * ldx + i0;
      __m512d x = _mm512_maskz_loadu_pd(mask, col);
      for (int j = 0; j < R; ++j)
        x = _mm512_fnmadd_pd(xv[j], _mm512_set1_pd(V[k + static_cast<Eigen::Index>(j) * ldv]), x);
      _mm512_mask_storeu_pd(col, mask, x);
    }
  }
}

/// Calls f(std::integral_constant<int, r>) for 1 <= r <= kSmallProductColumns.
template <typename F>
inline void withColumnCount(int r, F&& f) {
  switch (r) {
    case 1: return f(std::integral_constant<int, 1>{});
    case 2: return f(std::integral_constant<int, 2>{});
    case 3: return f(std::integral_constant<int, 3>{});
    case 4: return f(std::integral_constant<int, 4>{});
    case 5: return f(std::integral_constant<int, 5>{});
    case 6: return f(std::integral_constant<int, 6>{});
    case 7: return f(std::integral_constant<int, 7>{});
    default: return f(std::integral_constant<int, 8>{});
  }
}

/// XV (rows x r, column-major, stride ldxv) = X (rows x nf, stride ldx) V (nf x r, stride ldv),
/// 1 <= r <= kSmallProductColumns.
inline void smallProduct(const double* X, int ldx, int rows, int nf, const double* V, int ldv, int r, double* XV,
                         int ldxv) {
  withColumnCount(r, [&](auto R) { smallProductR<decltype(R)::value>(X, ldx, rows, nf, V, ldv, XV, ldxv); });
}

/// X (rows x nf, stride ldx) -= XV (rows x r, stride ldxv) V^T (V: nf x r, stride ldv),
/// 1 <= r <= kSmallProductColumns.
inline void smallSubtractProductTransposed(double* X, int ldx, int rows, int nf, const double* XV, int ldxv,
                                           const double* V, int ldv, int r) {
  withColumnCount(r, [&](auto R) { smallSubtractR<decltype(R)::value>(X, ldx, rows, nf, XV, ldxv, V, ldv); });
}

/// Lane q of out[p] = x[p] . v[q] over [0, n), for R vectors x and 8 vectors v (contiguous):
/// each packet of the x's is loaded once for the 8 v's, and each x's 8 sums take one transposing
/// reduction. Callers with fewer than 8 v's pass their first again (those lanes are not used):
/// with a constant count the R x 8 accumulators stay in registers (with a run-time count GCC
/// kept them on the stack: denseLevelRatioTest at 11 % of collision cold, twentieth session).
template <int R>
inline void eightDots(const double* const* x, const double* const* v, int n, __m512d* out) {
  __m512d acc[R][8];
  for (int p = 0; p < R; ++p)
    for (int q = 0; q < 8; ++q) acc[p][q] = _mm512_setzero_pd();
  for (int j = 0; j < n; j += 8) {
    const __mmask8 mask = rowMask(n - j);
    __m512d xj[R];
    for (int p = 0; p < R; ++p) xj[p] = _mm512_maskz_loadu_pd(mask, x[p] + j);
    for (int q = 0; q < 8; ++q) {
      const __m512d vq = _mm512_maskz_loadu_pd(mask, v[q] + j);
      for (int p = 0; p < R; ++p) acc[p][q] = _mm512_fmadd_pd(xj[p], vq, acc[p][q]);
    }
  }
  for (int p = 0; p < R; ++p) out[p] = sumEachOf8(acc[p]);
}

/// D (m x nf, row-major, row stride ldd) = A (m x n, row-major, row stride lda) Y (n x nf,
/// column-major, column stride ldy): a task block's coordinates in Y's free columns (buildBlock),
/// and with m = 1 a row of dots (columnDots). Two rows of A and 8 columns of Y at a time
/// (eightDots), each result stored as 8 consecutive entries of D's row. Eigen's product at these
/// sizes (6 x 36 by 36 x 30) packs both operands and runs its 24-row micro-kernel on 6 rows.
template <int R>
inline void rowsTimesColumnsR(const double* A, int lda, int n, const double* Y, int ldy, int nf, double* D, int ldd) {
  const double* x[R];
  for (int p = 0; p < R; ++p) x[p] = A + static_cast<Eigen::Index>(p) * lda;
  for (int c = 0; c < nf; c += 8) {
    const int cols = nf - c < 8 ? nf - c : 8;
    const double* y[8];
    for (int q = 0; q < 8; ++q) y[q] = Y + static_cast<Eigen::Index>(c + (q < cols ? q : 0)) * ldy;
    __m512d dots[R];
    eightDots<R>(x, y, n, dots);
    for (int p = 0; p < R; ++p) _mm512_mask_storeu_pd(D + static_cast<Eigen::Index>(p) * ldd + c, rowMask(cols), dots[p]);
  }
}

inline void smallRowsTimesColumns(const double* A, int lda, int m, int n, const double* Y, int ldy, int nf, double* D,
                                  int ldd) {
  int i = 0;
  for (; i + 2 <= m; i += 2)
    rowsTimesColumnsR<2>(A + static_cast<Eigen::Index>(i) * lda, lda, n, Y, ldy, nf, D + static_cast<Eigen::Index>(i) * ldd, ldd);
  if (i < m) rowsTimesColumnsR<1>(A + static_cast<Eigen::Index>(i) * lda, lda, n, Y, ldy, nf, D + static_cast<Eigen::Index>(i) * ldd, ldd);
}

/// X (rows x len, stride ldx) <- X (I - tau v v^T), v = [1; essential] (one Householder
/// reflection from the right, as Eigen's applyHouseholderOnTheRight): per packet of 8 rows,
/// X v in a register, then the rank-one update, while the packet's columns are in L1.
inline void smallApplyHouseholderOnTheRight(double* X, int ldx, int rows, int len, const double* essential, double tau) {
  const __m512d t = _mm512_set1_pd(tau);
  for (int i0 = 0; i0 < rows; i0 += 8) {
    const __mmask8 mask = rowMask(rows - i0);
    double* x0 = X + i0;
    __m512d acc = _mm512_maskz_loadu_pd(mask, x0);
    for (int k = 1; k < len; ++k)
      acc = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(mask, x0 + static_cast<Eigen::Index>(k) * ldx),
                            _mm512_set1_pd(essential[k - 1]), acc);
    acc = _mm512_mul_pd(acc, t);
    _mm512_mask_storeu_pd(x0, mask, _mm512_sub_pd(_mm512_maskz_loadu_pd(mask, x0), acc));
    for (int k = 1; k < len; ++k) {
      double* col = x0 + static_cast<Eigen::Index>(k) * ldx;
      _mm512_mask_storeu_pd(col, mask, _mm512_fnmadd_pd(acc, _mm512_set1_pd(essential[k - 1]), _mm512_maskz_loadu_pd(mask, col)));
    }
  }
}
#else
// Plain loops, correct but not faster than Eigen's products: the callers take Eigen's.
inline constexpr bool kHaveSmallProducts = false;
inline void smallProduct(const double* X, int ldx, int rows, int nf, const double* V, int ldv, int r, double* XV,
                         int ldxv) {
  for (int j = 0; j < r; ++j)
    for (int i = 0; i < rows; ++i) {
      double s = 0.0;
      for (int k = 0; k < nf; ++k) s += X[i + static_cast<Eigen::Index>(k) * ldx] * V[k + static_cast<Eigen::Index>(j) * ldv];
      XV[i + static_cast<Eigen::Index>(j) * ldxv] = s;
    }
}
inline void smallSubtractProductTransposed(double* X, int ldx, int rows, int nf, const double* XV, int ldxv,
                                           const double* V, int ldv, int r) {
  for (int k = 0; k < nf; ++k)
    for (int j = 0; j < r; ++j)
      for (int i = 0; i < rows; ++i)
        X[i + static_cast<Eigen::Index>(k) * ldx] -=
            XV[i + static_cast<Eigen::Index>(j) * ldxv] * V[k + static_cast<Eigen::Index>(j) * ldv];
}
inline void smallRowsTimesColumns(const double* A, int lda, int m, int n, const double* Y, int ldy, int nf, double* D,
                                  int ldd) {
  for (int i = 0; i < m; ++i)
    for (int c = 0; c < nf; ++c) {
      double s = 0.0;
      for (int k = 0; k < n; ++k) s += A[static_cast<Eigen::Index>(i) * lda + k] * Y[k + static_cast<Eigen::Index>(c) * ldy];
      D[static_cast<Eigen::Index>(i) * ldd + c] = s;
    }
}
inline void smallApplyHouseholderOnTheRight(double* X, int ldx, int rows, int len, const double* essential, double tau) {
  for (int i = 0; i < rows; ++i) {
    double acc = X[i];
    for (int k = 1; k < len; ++k) acc += X[i + static_cast<Eigen::Index>(k) * ldx] * essential[k - 1];
    acc *= tau;
    X[i] -= acc;
    for (int k = 1; k < len; ++k) X[i + static_cast<Eigen::Index>(k) * ldx] -= acc * essential[k - 1];
  }
}
#endif

}  // namespace hqp::detail
