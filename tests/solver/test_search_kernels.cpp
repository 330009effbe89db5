// Small kernels of the active search, both of their paths (plain loops for small blocks,
// Eigen above them) checked against independent computations:
// - a block's triangular solves (solver/src/hcod/small_triangular.hpp) against an LU solve of
//   the same triangle, in a buffer wider than the block (as a block's L);
// - A^T x by column dots (solver/src/hcod/column_dots.hpp) against sums written out;
// - the compact-WY products of few reflections (solver/src/hcod/small_products.hpp) against
//   Eigen's products, on slices of wider buffers (as Y's columns and a block's V);
// - the ratio test of a level of simple bounds, or of dense rows, 8 rows at a time
//   (ratio_test_bounds.hpp) against the row-by-row loop it replaces.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>
#include <vector>

#include "hcod/column_dots.hpp"
#include "hcod/ratio_test_bounds.hpp"
#include "hcod/small_products.hpp"
#include "hcod/small_triangular.hpp"

namespace {

using hqp::detail::columnDots;
using hqp::detail::kColumnDotsRowsUpTo;
using hqp::detail::kColumnDotsUpTo;
using hqp::detail::kMediumTriangular;
using hqp::detail::kSmallTriangular;
using hqp::detail::solveLowerInPlace;
using hqp::detail::solveLowerTransposedInPlace;

TEST(SmallTriangular, SolvesMatchAnLuSolveOfTheTriangle) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  const int n = 72;
  // Every size of the plain loops, of the right-looking solves above them, and Eigen's beyond.
  std::vector<int> sizes;
  for (int r = 1; r <= 2 * kSmallTriangular; ++r) sizes.push_back(r);
  for (int r : {12, 20, 33, kMediumTriangular - 1, kMediumTriangular, kMediumTriangular + 1, n - 2}) sizes.push_back(r);
  for (int trial = 0; trial < 20; ++trial) {
    for (int r : sizes) {
      Eigen::MatrixXd L(n, n + 1);  // a block's L: capacity x (capacity + 1), r x r used
      // Off-diagonal entries of size 1 / sqrt(r): a well-conditioned triangle at every size.
      for (int j = 0; j < L.cols(); ++j)
        for (int i = 0; i < n; ++i) L(i, j) = normal(rng) / std::sqrt(static_cast<double>(r));
      for (int i = 0; i < r; ++i) L(i, i) = (i % 2 ? -1.0 : 1.0) * (1.0 + std::abs(normal(rng)));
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

TEST(SmallProducts, MatchEigensProductsOnSlicesOfEveryShape) {
  // (Without AVX-512 these are the plain loops, which the solver does not call; checked all the same.)
  std::mt19937 rng(13);
  std::normal_distribution<double> normal;
  auto random = [&](int rows, int cols) { return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return normal(rng); })); };
  int checked = 0;
  for (int rows : {1, 5, 8, 9, 16, 36, 37}) {
    for (int nf : {1, 7, 27}) {
      for (int r = 1; r <= hqp::detail::kSmallProductColumns; ++r) {
        // X: nf columns from column 2 of a buffer with 3 spare rows below (stride rows + 3).
        Eigen::MatrixXd Xbuf = random(rows + 3, nf + 4), Vbuf = random(nf + 2, r + 1), XVbuf = random(rows + 5, r + 2);
        auto X = Xbuf.block(0, 2, rows, nf);
        auto V = Vbuf.block(1, 1, nf, r);
        const Eigen::MatrixXd expect_xv = X * V;
        const Eigen::MatrixXd XVbuf_before = XVbuf;
        hqp::detail::smallProduct(X.data(), static_cast<int>(Xbuf.outerStride()), rows, nf, V.data(),
                                  static_cast<int>(Vbuf.outerStride()), r, XVbuf.data(), static_cast<int>(XVbuf.outerStride()));
        EXPECT_LT((XVbuf.topLeftCorner(rows, r) - expect_xv).cwiseAbs().maxCoeff(), 1e-12 * (1 + nf))
            << "rows " << rows << " nf " << nf << " r " << r;
        // Nothing beyond the rows x r result is written (the last packet of rows is masked).
        EXPECT_EQ(XVbuf.bottomRows(5), XVbuf_before.bottomRows(5));
        EXPECT_EQ(XVbuf.rightCols(2), XVbuf_before.rightCols(2));

        const Eigen::MatrixXd XV = random(rows, r);
        const Eigen::MatrixXd Xbuf_before = Xbuf;
        const Eigen::MatrixXd expect_x = X - XV * V.transpose();
        hqp::detail::smallSubtractProductTransposed(X.data(), static_cast<int>(Xbuf.outerStride()), rows, nf, XV.data(),
                                                    static_cast<int>(XV.outerStride()), V.data(),
                                                    static_cast<int>(Vbuf.outerStride()), r);
        EXPECT_LT((X - expect_x).cwiseAbs().maxCoeff(), 1e-12 * (1 + r)) << "rows " << rows << " nf " << nf << " r " << r;
        EXPECT_EQ(Xbuf.bottomRows(3), Xbuf_before.bottomRows(3));
        EXPECT_EQ(Xbuf.leftCols(2), Xbuf_before.leftCols(2));
        EXPECT_EQ(Xbuf.rightCols(2), Xbuf_before.rightCols(2));
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 7 * 3 * hqp::detail::kSmallProductColumns);
}

TEST(SmallProducts, HouseholderReflectionMatchesEigens) {
  std::mt19937 rng(17);
  std::normal_distribution<double> normal;
  for (int rows : {1, 7, 8, 12, 36, 41}) {
    for (int len : {1, 2, 9, 30}) {
      Eigen::MatrixXd buf = Eigen::MatrixXd::NullaryExpr(rows + 2, len + 3, [&] { return normal(rng); });
      Eigen::VectorXd x = Eigen::VectorXd::NullaryExpr(len, [&] { return normal(rng); });
      Eigen::VectorXd essential(std::max(len - 1, 1));
      double tau = 0, beta = 0;
      auto ess = essential.head(len - 1);
      x.makeHouseholder(ess, tau, beta);
      Eigen::MatrixXd expect = buf;
      Eigen::VectorXd work(rows + 2);
      expect.block(0, 1, rows, len).applyHouseholderOnTheRight(ess, tau, work.data());
      hqp::detail::smallApplyHouseholderOnTheRight(buf.col(1).data(), static_cast<int>(buf.outerStride()), rows, len,
                                                   ess.data(), tau);
      // The reflected block matches; the rows below it and the other columns are untouched.
      EXPECT_LT((buf - expect).cwiseAbs().maxCoeff(), 1e-12 * (1 + len)) << "rows " << rows << " len " << len;
      EXPECT_EQ(buf.bottomRows(2), expect.bottomRows(2));
      EXPECT_EQ(buf.col(0), expect.col(0));
    }
  }
}

TEST(SmallProducts, RowsTimesColumnsMatchesEigensProduct) {
  // D = A Y for a block's rows (row-major slice of the workspace's A) and Y's last nf columns:
  // every row count up to kSmallRowsTimesColumnsUpTo (pairs of rows and a last single one), column
  // counts around the packet of 8, row lengths with and without a partial last packet.
  std::mt19937 rng(19);
  std::normal_distribution<double> normal;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  int checked = 0;
  for (int n : {1, 6, 8, 36, 41}) {
    for (int nf : {1, 5, 8, 9, 16, 30}) {
      if (nf > n) continue;
      for (int m = 1; m <= hqp::detail::kSmallRowsTimesColumnsUpTo; ++m) {
        // A: rows 1 .. m of a row-major buffer 3 entries wider than n; Y: n x (n + 2), its last nf
        // columns; D: a row-major buffer with spare rows and columns, which must stay untouched.
        RowMajor Abuf = RowMajor::NullaryExpr(m + 2, n + 3, [&] { return normal(rng); });
        Eigen::MatrixXd Y = Eigen::MatrixXd::NullaryExpr(n, n + 2, [&] { return normal(rng); });
        RowMajor Dbuf = RowMajor::NullaryExpr(m + 2, nf + 3, [&] { return normal(rng); });
        const RowMajor before = Dbuf;
        const auto A = Abuf.block(1, 0, m, n);
        const Eigen::MatrixXd expect = A * Y.rightCols(nf);
        hqp::detail::smallRowsTimesColumns(A.data(), static_cast<int>(Abuf.outerStride()), m, n,
                                           Y.data() + static_cast<Eigen::Index>(n + 2 - nf) * Y.outerStride(),
                                           static_cast<int>(Y.outerStride()), nf, Dbuf.data(),
                                           static_cast<int>(Dbuf.outerStride()));
        EXPECT_LT((Dbuf.topLeftCorner(m, nf) - expect).cwiseAbs().maxCoeff(), 1e-12 * (1 + n))
            << "m " << m << " n " << n << " nf " << nf;
        EXPECT_EQ(Dbuf.bottomRows(2), before.bottomRows(2)) << "m " << m << " n " << n << " nf " << nf;
        EXPECT_EQ(Dbuf.topRightCorner(m, 3), before.topRightCorner(m, 3)) << "m " << m << " n " << n << " nf " << nf;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 18 * hqp::detail::kSmallRowsTimesColumnsUpTo);
}

/// A ratio test's running choice: nothing found yet (every third trial but one), or a row of an
/// earlier level (1000) blocking at `step`.
struct RatioChoice {
  double best = 1.0;
  int blocking = -1;
  signed char side = 0;
};
RatioChoice startingChoice(int trial, double step) {
  if (trial % 3 != 1) return {};
  return {step, 1000, 1};
}

/// A workspace sized for one level of matrix A, its rows copied into ws.A.
hqp::detail::Workspace oneLevelWorkspace(const Eigen::MatrixXd& A) {
  hqp::Problem p;
  p.n = static_cast<int>(A.cols());
  hqp::Level L;
  L.A = A;
  L.lb.resize(A.rows());
  L.ub.resize(A.rows());
  p.levels.push_back(L);
  hqp::detail::Workspace ws;
  ws.resize(p);
  ws.A.topRows(A.rows()) = A;
  return ws;
}

/// Row g's bounds as the kernels meet them (each side infinite with probability inf_share; an
/// equality with 0.1) and its block (active with 0.3, block 0 included), then the copies the
/// kernels read (prepareRows' bnd_*; the row's norm, variable and coefficient set before).
void drawBoundsAndBlock(hqp::detail::Workspace& ws, int g, double inf_share, std::mt19937& rng) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  hqp::detail::RowInfo& r = ws.rows[g];
  r.lb = unit(rng) < inf_share ? -kInf : -unit(rng);
  r.ub = unit(rng) < inf_share ? kInf : unit(rng);
  if (unit(rng) < 0.1) r.ub = r.lb = -0.5 * unit(rng);
  r.equality = r.lb == r.ub;
  r.block = unit(rng) < 0.3 ? std::uniform_int_distribution<int>(0, 3)(rng) : -1;
  ws.bnd_var[g] = r.bound_var;
  ws.bnd_coef[g] = r.bound_coef;
  ws.bnd_lb[g] = r.lb;
  ws.bnd_ub[g] = r.ub;
  ws.bnd_norm[g] = r.norm;
}

/// The kernel's choice is the row loop's: the same row and side, the step to `tolerance`
/// (relative). Counts whether a row of the level blocked or the given choice was kept.
::testing::AssertionResult sameChoice(const RatioChoice& loop, const RatioChoice& kernel, double tolerance, int trial,
                                      int& blocked, int& kept_given) {
  blocked += kernel.blocking >= 0 && kernel.blocking != 1000;
  kept_given += kernel.blocking == 1000;
  if (kernel.blocking != loop.blocking || kernel.side != loop.side ||
      !(std::abs(kernel.best - loop.best) <= tolerance * (1.0 + loop.best)))
    return ::testing::AssertionFailure() << "trial " << trial << ": kernel row " << kernel.blocking << " step "
                                         << kernel.best << " side " << int(kernel.side) << ", loop row "
                                         << loop.blocking << " step " << loop.best << " side " << int(loop.side);
  return ::testing::AssertionSuccess();
}

/// ActiveSearch::ratioTest's loop for rows [first, end) of simple bounds (not under Bland's rule).
void scalarBoundRatioTest(const hqp::detail::Workspace& ws, int first, int end, const Eigen::VectorXd& d,
                          const Eigen::VectorXd& u, double dn, double& best, int& blocking, signed char& side) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int g = first; g < end; ++g) {
    const hqp::detail::RowInfo& r = ws.rows[g];
    if (r.block >= 0 || r.equality) continue;
    const double ad = r.bound_coef * d[r.bound_var];
    if (std::abs(ad) <= 1e-12 * r.norm * dn) continue;
    const double bound = ad > 0 ? r.ub : r.lb;
    if (std::abs(bound) == kInf) continue;
    const double t = std::max((bound - r.bound_coef * u[r.bound_var]) / ad, 0.0);
    if (t >= 1.0) continue;
    if (blocking < 0 || t < best) {
      best = t;
      blocking = g;
      side = ad > 0 ? 1 : -1;
    }
  }
}

TEST(BoundRatioTest, MatchesTheRowByRowLoop) {
  // Without AVX-512 VL the solver runs the row-by-row loop only: nothing else to compare.
  if (!hqp::detail::kHaveBoundRatioTest) return;
  std::mt19937 rng(23);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int blocked = 0, kept_given = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 3 + trial % 40;
    const int rows = 1 + trial % 29;
    // (The rows of A stay zero: the kernel reads a bound through its variable and coefficient.)
    hqp::detail::Workspace ws = oneLevelWorkspace(Eigen::MatrixXd::Zero(rows, n));
    for (int g = 0; g < rows; ++g) {
      hqp::detail::RowInfo& r = ws.rows[g];
      r.bound_var = std::uniform_int_distribution<int>(0, n - 1)(rng);
      r.bound_coef = (unit(rng) < 0.5 ? -1.0 : 1.0) * (0.2 + unit(rng));
      r.norm = std::abs(r.bound_coef);
      drawBoundsAndBlock(ws, g, 0.15, rng);
    }
    Eigen::VectorXd u(n), d(n);
    for (int j = 0; j < n; ++j) {
      u[j] = 0.6 * normal(rng);                         // some rows already beyond a bound (t = 0)
      d[j] = unit(rng) < 0.1 ? 0.0 : 2.0 * normal(rng);  // some variables do not move
    }
    if (trial % 7 == 0) d[0] = 1e-15;  // below the "moves" threshold
    const double dn = d.norm();
    // Start from nothing found, or from a row of an earlier level with some step.
    const RatioChoice start = startingChoice(trial, unit(rng));
    double best_ref = start.best, best = start.best;
    int blocking_ref = start.blocking, blocking = start.blocking;
    signed char side_ref = start.side, side = start.side;
    scalarBoundRatioTest(ws, 0, rows, d, u, dn, best_ref, blocking_ref, side_ref);
    hqp::detail::boundLevelRatioTest(ws, 0, rows, d.data(), u.data(), dn, &best, &blocking, &side);
    // The same row; its step to the last bit or two (the compiler may contract coef * u and the
    // difference into one FMA in the loop or in the kernel).
    ASSERT_TRUE(sameChoice({best_ref, blocking_ref, side_ref}, {best, blocking, side}, 1e-14, trial, blocked, kept_given));
  }
  // Both outcomes occur often: a row of the level blocks, or the step given stays the best.
  EXPECT_GT(blocked, 1000);
  EXPECT_GT(kept_given, 100);
}

TEST(DenseRatioTest, MatchesTheRowByRowLoop) {
  // Without AVX-512 VL the solver runs the row-by-row loop only: nothing else to compare.
  if (!hqp::detail::kHaveBoundRatioTest) return;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::mt19937 rng(29);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int blocked = 0, kept_given = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 2 + trial % 45;  // partial and whole packets of columns, up to 6 of them
    const int rows = 1 + trial % 27;
    hqp::detail::Workspace ws = oneLevelWorkspace(Eigen::MatrixXd::NullaryExpr(rows, n, [&] { return normal(rng); }));
    for (int g = 0; g < rows; ++g) {
      ws.rows[g].norm = ws.A.row(g).norm();
      drawBoundsAndBlock(ws, g, 0.3, rng);  // more one-sided rows, as collision rows
    }
    Eigen::VectorXd u(n), d(n);
    for (int j = 0; j < n; ++j) {
      u[j] = 0.3 * normal(rng);
      d[j] = 2.0 * normal(rng);
    }
    const double dn = d.norm();
    const RatioChoice start = startingChoice(trial, unit(rng));
    double best_ref = start.best, best = start.best;
    int blocking_ref = start.blocking, blocking = start.blocking;
    signed char side_ref = start.side, side = start.side;
    // The row loop, as ActiveSearch::ratioTest runs it (a dot per row and vector).
    for (int g = 0; g < rows; ++g) {
      const hqp::detail::RowInfo& r = ws.rows[g];
      if (r.block >= 0 || r.equality) continue;
      const double ad = ws.A.row(g).dot(d);
      if (std::abs(ad) <= 1e-12 * r.norm * dn) continue;
      const double bound = ad > 0 ? r.ub : r.lb;
      if (std::abs(bound) == kInf) continue;
      const double t = std::max((bound - ws.A.row(g).dot(u)) / ad, 0.0);
      if (t >= 1.0) continue;
      if (blocking_ref < 0 || t < best_ref) {
        best_ref = t;
        blocking_ref = g;
        side_ref = ad > 0 ? 1 : -1;
      }
    }
    hqp::detail::denseLevelRatioTest(ws, 0, rows, d.data(), u.data(), dn, &best, &blocking, &side);
    // The products add in another order: the same row, its step to rounding.
    ASSERT_TRUE(sameChoice({best_ref, blocking_ref, side_ref}, {best, blocking, side}, 1e-12, trial, blocked, kept_given));
  }
  EXPECT_GT(blocked, 500);
  EXPECT_GT(kept_given, 30);
}

}  // namespace
