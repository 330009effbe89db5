// Equality-only stacks: the fast recursion of paper Sec. VI, eq. (30)-(31),
//   u_k = u_{k-1} + Z_{k-1} Y_k L_k^{-1} V_k^T (e_k - J_k u_{k-1}),
// computed on the stacked rows. Y is never formed: the Householder reflections
// of level k are applied, as one compact-WY block (two matrix products), to the
// rows of the levels below, which gives J_{k+1} Z_k directly; u is recovered at
// the end by applying the reflections to y (O(n r)).
#include "equality_fast_path.hpp"

#include "block_reflector.hpp"
#include "plane_rotation.hpp"

#include <Eigen/Householder>
#include <algorithm>
#include <cmath>

namespace hqp::detail {
Status solveEqualityOnly(Workspace& ws, const SolverOptions& options) {
  const Problem& p = *ws.problem;
  const int n = ws.n;
  const int total = ws.level_offset[ws.levels];
  const double threshold = options.rank_threshold;
  auto M = ws.eq_M.topRows(total);
  auto& V = ws.eq_V;
  V.setZero();
  for (int k = 0; k < ws.levels; ++k) {
    const Level& L = p.levels[k];
    if (L.rows() == 0) continue;
    M.middleRows(ws.level_offset[k], L.rows()) = ws.A.middleRows(ws.level_offset[k], L.rows());
    ws.eq_b.segment(ws.level_offset[k], L.rows()) = L.lb;
  }
  ws.eq_y.setZero();
  int c0 = 0;  // columns (coordinates) fixed by the levels above
  for (int k = 0; k < ws.levels; ++k) {
    const int o = ws.level_offset[k];
    const int m = ws.level_rows[k];
    Block& B = ws.blocks[2 * k + 1];
    B.rows.clear();
    for (int i = 0; i < m; ++i) {
      B.rows.push_back(o + i);
      ws.rows[o + i].block = 2 * k + 1;
    }
    B.c0 = c0;
    B.r = 0;
    if (m == 0) continue;
    const int nf = n - c0;
    auto R = M.block(o, c0, m, nf);
    // Row-wise reduction of the level (eq. 19), rank decided row by row.
    int r = 0;
    ws.nrows.clear();
    for (int i = 0; i < m; ++i) {
      const double rho = r < nf ? R.row(i).segment(r, nf - r).norm() : 0.0;
      if (r < nf && rho > threshold * std::max(1.0, ws.rows[o + i].norm)) {
        const int len = nf - r;
        double tau = 0, beta = 0;
        auto essential = V.col(c0 + r).segment(c0 + r + 1, len - 1);
        R.row(i).segment(r, len).makeHouseholder(essential, tau, beta);
        V(c0 + r, c0 + r) = 1.0;
        ws.eq_tau[c0 + r] = tau;
        if (i + 1 < m)
          R.block(i + 1, r, m - i - 1, len).applyHouseholderOnTheRight(essential, tau, ws.hh_work.data());
        R(i, r) = beta;
        R.row(i).segment(r + 1, len - 1).setZero();
        ws.lrow_of[r] = i;
        ++r;
      } else {
        if (r < nf) R.row(i).segment(r, nf - r).setZero();
        ws.nrows.push_back(i);
      }
    }
    B.r = r;
    // Levels below see this level's reflections as one block: J Z_k = J Z_{k-1} (I - V T V^T).
    const int below = total - o - m;
    if (r > 0 && below > 0) {
      auto Vk = V.block(c0, c0, nf, r);
      auto T = ws.eq_T.topLeftCorner(r, r);
      blockReflectorFactor(Vk, ws.eq_tau.data() + c0, r, T);
      applyBlockReflectorOnTheRight(M.block(o + m, c0, below, nf), Vk, T, ws.eq_W1.topLeftCorner(below, r));
    }
    // W of the level: fold dependent rows into the L rows (over their whole
    // length, the target included), so that they end as the level's residual.
    auto W = B.W.topLeftCorner(m, m);
    W.setZero();
    for (int q = 0; q < r; ++q) W(ws.lrow_of[q], q) = 1.0;
    for (int q = 0; q < static_cast<int>(ws.nrows.size()); ++q) W(ws.nrows[q], r + q) = 1.0;
    for (int q = 0; q < static_cast<int>(ws.nrows.size()); ++q) {
      const int xi = ws.nrows[q];
      for (int pp = r - 1; pp >= 0; --pp) {
        const int li = ws.lrow_of[pp];
        const double b = M(o + xi, c0 + pp);
        if (b == 0.0) continue;
        const double a = M(o + li, c0 + pp);
        const double rho = planeNorm(a, b);
        const double c = a / rho, s = b / rho;
        const int len = c0 + pp + 1;
        for (int j = 0; j < len; ++j) {
          const double x = M(o + li, j), y = M(o + xi, j);
          M(o + li, j) = c * x + s * y;
          M(o + xi, j) = -s * x + c * y;
        }
        const double x = ws.eq_b[o + li], y = ws.eq_b[o + xi];
        ws.eq_b[o + li] = c * x + s * y;
        ws.eq_b[o + xi] = -s * x + c * y;
        for (int j = 0; j < m; ++j) {
          const double wx = W(j, pp), wy = W(j, r + q);
          W(j, pp) = c * wx + s * wy;
          W(j, r + q) = -s * wx + c * wy;
        }
      }
    }
    // Forward substitution on the L rows: y_k = L_k^{-1} (V_k^T e_k - M_k y_{<k}), eq. (31).
    for (int pp = 0; pp < r; ++pp) {
      const int row = o + ws.lrow_of[pp];
      const int len = c0 + pp;
      const double s = M.row(row).head(len).dot(ws.eq_y.head(len));
      ws.eq_y[len] = (ws.eq_b[row] - s) / M(row, len);
      ws.eq_lrow[o + pp] = ws.lrow_of[pp];
    }
    c0 += r;
  }
  ws.eq_rank = c0;
  // u = Y y, Y = H_0 H_1 ... H_{c0-1}: the coordinates beyond c0 stay 0 (minimum norm).
  ws.u = ws.eq_y;
  for (int pp = c0 - 1; pp >= 0; --pp) {
    auto v = V.col(pp).tail(n - pp);
    auto x = ws.u.tail(n - pp);
    const double d = v.dot(x);
    x.noalias() -= (ws.eq_tau[pp] * d) * v;
  }
  return Status::Optimal;
}

void equalityMultipliers(Workspace& ws, int k, Eigen::Ref<Eigen::VectorXd> lambda) {
  // Eq. (39) on the stacked factorisation: g = -A_k^T w_k in Y coordinates,
  // then back-substitution level by level with L_j^T and the M_j part.
  const int n = ws.n;
  const Problem& p = *ws.problem;
  lambda.setZero();
  const int o = ws.level_offset[k];
  const Level& Lk = p.levels[k];
  ws.g.setZero();
  for (int i = 0; i < Lk.rows(); ++i) {
    const double w = ws.rowDot(o + i, ws.u) - Lk.lb[i];
    lambda[o + i] = w;
    ws.addRowTo(o + i, -w, ws.g);
  }
  // g_y = Y^T g = H_{r-1} ... H_0 g
  for (int pp = 0; pp < ws.eq_rank; ++pp) {
    auto v = ws.eq_V.col(pp).tail(n - pp);
    auto x = ws.g.tail(n - pp);
    const double d = v.dot(x);
    x.noalias() -= (ws.eq_tau[pp] * d) * v;
  }
  const auto& M = ws.eq_M;
  for (int j = k - 1; j >= 0; --j) {
    const Block& B = ws.blocks[2 * j + 1];
    const int r = B.r, c0 = B.c0, oj = ws.level_offset[j], m = ws.level_rows[j];
    if (m == 0) continue;
    auto mu = ws.yseg.head(r);
    for (int pp = r - 1; pp >= 0; --pp) {
      double s = ws.g[c0 + pp];
      for (int q = pp + 1; q < r; ++q) s -= M(oj + ws.eq_lrow[oj + q], c0 + pp) * mu[q];
      mu[pp] = s / M(oj + ws.eq_lrow[oj + pp], c0 + pp);
    }
    for (int pp = 0; pp < r; ++pp) ws.g.head(c0).noalias() -= mu[pp] * M.row(oj + ws.eq_lrow[oj + pp]).head(c0).transpose();
    auto lam = ws.lam_rows.head(m);
    lam.noalias() = B.W.topLeftCorner(m, r) * mu;
    for (int i = 0; i < m; ++i) lambda[oj + i] = lam[i];
  }
}

}  // namespace hqp::detail
