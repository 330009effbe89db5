// Small kernels of the active search, both of their paths (plain loops for small blocks,
// Eigen above them) checked against independent computations:
// - a block's triangular solves (solver/src/hcod/small_triangular.hpp) against an LU solve of
//   the same triangle, in a buffer wider than the block (as a block's L);
// - A^T x by column dots (solver/src/hcod/column_dots.hpp) against sums written out.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "hcod/column_dots.hpp"
#include "hcod/small_triangular.hpp"

namespace {

using hqp::detail::columnDots;
using hqp::detail::kColumnDotsRowsUpTo;
using hqp::detail::kColumnDotsUpTo;
using hqp::detail::kSmallTriangular;
using hqp::detail::solveLowerInPlace;
using hqp::detail::solveLowerTransposedInPlace;

TEST(SmallTriangular, SolvesMatchAnLuSolveOfTheTriangle) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  const int n = 12;
  for (int trial = 0; trial < 50; ++trial) {
    for (int r = 1; r <= 2 * kSmallTriangular; ++r) {
      Eigen::MatrixXd L(n, n + 1);  // a block's L: capacity x (capacity + 1), r x r used
      for (int j = 0; j < L.cols(); ++j)
        for (int i = 0; i < n; ++i) L(i, j) = normal(rng);
      for (int i = 0; i < r; ++i) L(i, i) = (i % 2 ? -1.0 : 1.0) * (1.0 + std::abs(L(i, i)));
      // The upper part of the r x r corner is not maintained in a block's L: it must not be read.
      const Eigen::MatrixXd T = L.topLeftCorner(r, r).triangularView<Eigen::Lower>();
      Eigen::VectorXd b(r);
      for (int i = 0; i < r; ++i) b[i] = normal(rng);

      Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
      x.head(r) = b;
      solveLowerInPlace(L, r, x.head(r));
      const Eigen::VectorXd expect = T.fullPivLu().solve(b);
      EXPECT_LE((x.head(r) - expect).norm(), 1e-12 * (1.0 + expect.norm())) << "L x = b, r = " << r;
      EXPECT_TRUE((x.tail(n - r).array() == 0.0).all()) << "entries beyond r written, r = " << r;

      Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
      y.head(r) = b;
      solveLowerTransposedInPlace(L, r, y.head(r));
      const Eigen::VectorXd expect_t = T.transpose().fullPivLu().solve(b);
      EXPECT_LE((y.head(r) - expect_t).norm(), 1e-12 * (1.0 + expect_t.norm())) << "L^T y = b, r = " << r;
      EXPECT_TRUE((y.tail(n - r).array() == 0.0).all()) << "entries beyond r written, r = " << r;
    }
  }
}

/// Column c of A (its first `rows` entries) times x, summed in a plain loop.
double sumWrittenOut(const Eigen::MatrixXd& A, int c, const Eigen::VectorXd& x, int rows) {
  double sum = 0.0;
  for (int i = 0; i < rows; ++i) sum += A(i, c) * x[i];
  return sum;
}

TEST(ColumnDots, MatchSumsWrittenOutOnBlocksOfEveryWidth) {
  std::mt19937 rng(12);
  std::normal_distribution<double> normal;
  const int n = 36;
  Eigen::MatrixXd Y(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) Y(i, j) = normal(rng);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = normal(rng);
  for (int c0 : {0, 5}) {
    for (int r = 1; r <= n - c0; ++r) {
      Eigen::VectorXd out = Eigen::VectorXd::Constant(n, -7.0);
      auto head = out.head(r);
      columnDots(Y.middleCols(c0, r), x, head);
      for (int c = 0; c < r; ++c) {
        const double expect = sumWrittenOut(Y, c0 + c, x, n);
        EXPECT_NEAR(out[c], expect, 1e-12 * (1.0 + std::abs(expect))) << "column " << c0 + c << ", r = " << r;
      }
      for (int c = r; c < n; ++c) EXPECT_EQ(out[c], -7.0) << "entry beyond r written, r = " << r;
    }
  }
  // Long columns take Eigen's product.
  {
    const int m = kColumnDotsRowsUpTo + 8;
    Eigen::MatrixXd B(m, 5);
    Eigen::VectorXd v(m);
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < m; ++i) B(i, j) = normal(rng);
    for (int i = 0; i < m; ++i) v[i] = normal(rng);
    Eigen::VectorXd out(5);
    columnDots(B, v, out);
    for (int c = 0; c < 5; ++c) {
      const double expect = sumWrittenOut(B, c, v, m);
      EXPECT_NEAR(out[c], expect, 1e-12 * (1.0 + std::abs(expect))) << "long column " << c;
    }
  }
  // A block of rows too (W^T (e - A u) over a block's m rows), both paths.
  for (int r : {3, kColumnDotsUpTo + 4}) {
    const int m = 24;
    Eigen::VectorXd out(r);
    columnDots(Y.topLeftCorner(m, r), x.head(m), out);
    for (int c = 0; c < r; ++c) {
      const double expect = sumWrittenOut(Y, c, x, m);
      EXPECT_NEAR(out[c], expect, 1e-12 * (1.0 + std::abs(expect))) << "m x r block, r = " << r;
    }
  }
}

}  // namespace
