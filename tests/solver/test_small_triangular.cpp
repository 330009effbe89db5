// The search's triangular solves with a block's L (solver/src/hcod/small_triangular.hpp):
// the plain loops used for small blocks and Eigen's solver used above them, both checked
// against an LU solve of the same triangle, in a buffer wider than the block (as a block's L).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "hcod/small_triangular.hpp"

namespace {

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

}  // namespace
