// A^T x for a column-major block A of few short columns (Y_b^T g of the multipliers, eq. 39;
// Z^T u and W^T (e - A u) of the targets, eq. 31): one contiguous dot per column up to
// kColumnDotsUpTo columns of at most kColumnDotsRowsUpTo rows. Eigen's transposed
// matrix-vector product, which handles such a product as a row-major one, costs more there
// (36 rows on the AVX-512 machine: 2, 3, 6, 12 columns 34, 39, 50, 66 ns against 18, 22, 33,
// 53 ns by dots); with longer columns it is the faster (200 rows, 16 columns: 116 against
// 160 ns). More than kColumnDotsUpTo short columns (AVX-512, contiguous operands) take
// smallRowsTimesColumns with x as a one-row matrix: 8 dots per pass over x and one
// transposing reduction (collision cold 40.8 -> 40.3 us over three pairs). For every width,
// dots included, the nineteenth session measured such a kernel neutral on collision and 1.5 %
// slower on humanoid: the dots stay below 17 columns.
#pragma once

#include <Eigen/Core>

#include "small_products.hpp"

namespace hqp::detail {

constexpr int kColumnDotsUpTo = 16;
constexpr int kColumnDotsRowsUpTo = 64;

/// out[0, A.cols()) = A^T x.
template <typename Block, typename Vector, typename Out>
inline void columnDots(const Block& A, const Vector& x, Out&& out) {
  const Eigen::Index r = A.cols();
  if (r > kColumnDotsUpTo || A.rows() > kColumnDotsRowsUpTo) {
    // Many short columns (a pre block of 17-26 hard rows, a row's coordinates in 17-36 free
    // columns): 8 columns at a time with one transposing reduction (x as a one-row matrix).
    if (kHaveSmallProducts && A.rows() <= kColumnDotsRowsUpTo && A.innerStride() == 1 && x.innerStride() == 1 &&
        out.innerStride() == 1) {
      smallRowsTimesColumns(x.data(), 0, 1, static_cast<int>(A.rows()), A.data(), static_cast<int>(A.outerStride()),
                            static_cast<int>(r), out.data(), 0);
      return;
    }
    out.noalias() = A.transpose() * x;
    return;
  }
  for (Eigen::Index i = 0; i < r; ++i) out[i] = A.col(i).dot(x);
}

}  // namespace hqp::detail
