// The implicit-basis replay for a set with conflicts (paper Sec. V, eq. 16-23,
// with Y kept as its reflections): a row that adds no rank to an own block is
// an N row, the level keeps a slack (eq. 40-43), and its stage has non-zero
// multipliers. The stages are then not order-independent (as they are for
// implicit_replay.cpp's first factorisation), so the rows are factorised in
// priority order, block after block: bounds met before any reflection by
// column swaps, every other row by one reflection. A block with N rows gets
// a small Householder QR of its coordinates on its own columns (its W and L of
// eq. 19); the others are lower triangular already.
#include <algorithm>
#include <cmath>

#include <Eigen/Householder>

#include "active_search.hpp"
#include "implicit_basis.hpp"

namespace hqp::detail {

using namespace implicit_basis;

namespace {

/// Block b's coordinates on its own columns, column-major m x r, then its QR.
Eigen::Map<Eigen::MatrixXd> blockQr(Workspace& ws, int b) {
  const int m = ws.ib_block_first[b + 1] - ws.ib_block_first[b];
  return Eigen::Map<Eigen::MatrixXd>(ws.ib_C.data() + static_cast<std::ptrdiff_t>(ws.ib_block_first[b]) * ws.n, m,
                                     ws.ib_block_r[b]);
}

/// v (m) <- Q^T v (transpose) or Q v with the reflections of block b's QR.
void applyQ(Workspace& ws, int b, Eigen::Ref<Eigen::VectorXd> v, bool transpose) {
  auto C = blockQr(ws, b);
  const int m = static_cast<int>(C.rows()), r = static_cast<int>(C.cols());
  const int c0 = ws.ib_block_c0[b];
  for (int q = 0; q < r; ++q) {
    const int j = transpose ? q : r - 1 - q;
    v.tail(m - j).applyHouseholderOnTheLeft(C.col(j).tail(m - j - 1), ws.ib_qr_tau[c0 + j], ws.ib_w.data());
  }
}

}  // namespace

int ActiveSearch::factorHierarchical(int identity_block) {
  const int n = ws_.n, p = ws_.levels;
  const int num_blocks = 2 * p + 1;
  auto& X = ws_.ib_X;
  for (int j = 0; j < n; ++j) ws_.ib_var_of_col[j] = ws_.ib_col_of_var[j] = j;
  bool reflected_any = false;
  int slots = 0, piv = 0;
  double* P = ws_.ib_P.data();
  for (int b = 0; b < num_blocks; ++b) {
    const Block& B = ws_.blocks[b];
    ws_.ib_block_first[b] = slots;
    ws_.ib_block_c0[b] = piv;
    ws_.ib_block_r[b] = 0;
    ws_.ib_block_nrows[b] = 0;
    if (b == identity_block) continue;
    const bool own = (b % 2 == 1) && b < 2 * p;
    if (own && piv == n && B.m() > 0) {
      // No column left (a regularisation level below a level that took them
      // all): every row is an N row, and its coordinates are never needed:
      // its residual is a u - t once u is known (solveHierarchical), its
      // multipliers are its residuals, and the gradient of the level is taken
      // to coordinates once (certifyHierarchical). Saves a reflection of every
      // row through every pivot.
      if (slots + B.m() > static_cast<int>(X.rows())) return -1;
      for (int i = 0; i < B.m(); ++i) ws_.ib_slot_row[slots++] = B.rows[i];
      ws_.ib_block_nrows[b] = B.m();
      continue;
    }
    for (int first = 0; first < B.m(); first += kLanes) {
      const int lanes = std::min(kLanes, B.m() - first);
      if (slots + lanes > static_cast<int>(X.rows())) return -1;
      std::fill(P, P + static_cast<std::ptrdiff_t>(n) * kLanes, 0.0);
      for (int q = 0; q < lanes; ++q) {
        const RowInfo& r = ws_.rows[B.rows[first + q]];
        if (r.bound_var >= 0) {
          P[ws_.ib_col_of_var[r.bound_var] * kLanes + q] = r.bound_coef;
        } else {
          const double* a = ws_.A.row(B.rows[first + q]).data();
          for (int c = 0; c < n; ++c) P[c * kLanes + q] = a[ws_.ib_var_of_col[c]];
        }
      }
      for (int c = 0; c < piv; ++c) reflectPacket(ws_, c, P);
      for (int q = 0; q < lanes; ++q) {
        const int g = B.rows[first + q];
        const RowInfo& r = ws_.rows[g];
        const int len = n - piv;
        auto rest = ws_.ib_w.head(len);
        for (int j = 0; j < len; ++j) rest[j] = P[(piv + j) * kLanes + q];
        const bool independent = len > 0 && addsRank(rest.norm(), r.norm, opt_.rank_threshold);
        if (!independent) {
          // An N row: its part beyond the current rank is dropped (eq. 19).
          if (!own) return -1;  // a hard row that adds no rank: left to the explicit HCOD
          for (int j = piv; j < n; ++j) P[j * kLanes + q] = 0.0;
          ++ws_.ib_block_nrows[b];
        } else if (r.bound_var >= 0 && !reflected_any) {
          const int c_swap = ws_.ib_col_of_var[r.bound_var];  // Y is still P: e_c moves to the pivot
          moveVariableColumn(ws_, r.bound_var, piv);
          for (int l = 0; l < kLanes; ++l) std::swap(P[piv * kLanes + l], P[c_swap * kLanes + l]);
          ws_.ib_tau[piv] = 0.0;
          ++piv;
        } else {
          reflectLaneToPivot(ws_, P, q, piv, rest);
          reflected_any = true;
          ++piv;
        }
        double* x = X.row(slots).data();  // zero beyond its pivot (its block's QR reads up to the block's rank)
        for (int j = 0; j < n; ++j) x[j] = P[j * kLanes + q];
        ws_.ib_slot_row[slots] = g;
        ++slots;
      }
    }
    ws_.ib_block_r[b] = piv - ws_.ib_block_c0[b];
    if (ws_.ib_block_nrows[b] > 0) {
      // W and L of the block (eq. 19): a QR of its coordinates on its columns.
      ws_.ib_block_first[b + 1] = slots;
      auto C = blockQr(ws_, b);
      const int m = static_cast<int>(C.rows()), r = static_cast<int>(C.cols()), c0 = ws_.ib_block_c0[b];
      for (int i = 0; i < m; ++i) C.row(i) = X.row(ws_.ib_block_first[b] + i).segment(c0, r);
      for (int j = 0; j < r; ++j) {
        double beta = 0;
        C.col(j).tail(m - j).makeHouseholderInPlace(ws_.ib_qr_tau[c0 + j], beta);
        C(j, j) = beta;
        if (j + 1 < r)
          C.bottomRightCorner(m - j, r - j - 1)
              .applyHouseholderOnTheLeft(C.col(j).tail(m - j - 1), ws_.ib_qr_tau[c0 + j], ws_.ib_w.data());
      }
    }
  }
  ws_.ib_block_first[num_blocks] = slots;
  ws_.ib_pivots = piv;
  return slots;
}

void ActiveSearch::solveHierarchical(int identity_block) {
  const int n = ws_.n, p = ws_.levels;
  const auto& X = ws_.ib_X;
  auto& y = ws_.ib_y;
  auto& s = ws_.ib_s;
  // Eq. (31) block by block: the point of blocks < b fixed, block b's LSE.
  for (int b = 0; b < 2 * p + 1; ++b) {
    const int first = ws_.ib_block_first[b], m = ws_.ib_block_first[b + 1] - first;
    if (m == 0 || b == identity_block) continue;
    const int c0 = ws_.ib_block_c0[b], r = ws_.ib_block_r[b];
    if (c0 == n) continue;  // no column left: its residuals below, from u
    for (int i = 0; i < m; ++i)
      s[i] = ws_.rows[ws_.ib_slot_row[first + i]].target() - X.row(first + i).head(c0).dot(y.head(c0));
    if (ws_.ib_block_nrows[b] == 0) {
      for (int i = 0; i < m; ++i)
        y[c0 + i] = (s[i] - X.row(first + i).segment(c0, i).dot(y.segment(c0, i))) / X(first + i, c0 + i);
      for (int i = 0; i < m; ++i) ws_.ib_wrow[first + i] = X.row(first + i).segment(c0, i + 1).dot(y.segment(c0, i + 1)) - s[i];
      continue;
    }
    // min ||C y_b - s||: y_b = R^-1 (Q^T s)_r; the residual is -Q [0; (Q^T s)_{r..}].
    auto sb = s.head(m);
    applyQ(ws_, b, sb, true);
    auto C = blockQr(ws_, b);
    y.segment(c0, r) = sb.head(r);
    C.topLeftCorner(r, r).triangularView<Eigen::Upper>().solveInPlace(y.segment(c0, r));
    sb.head(r).setZero();
    sb.tail(m - r) = -sb.tail(m - r);
    applyQ(ws_, b, sb, false);
    for (int i = 0; i < m; ++i) ws_.ib_wrow[first + i] = sb[i];
  }
  const int piv = ws_.ib_pivots;
  if (identity_block >= 0) {
    toCoordinates(ws_, piv, ws_.identity_target[identity_block / 2].data(), ws_.ib_t.data());
    y.tail(n - piv) = ws_.ib_t.tail(n - piv) / ws_.identity_coef[identity_block / 2];
  } else {
    y.tail(n - piv).setZero();
  }
  ws_.ib_w = y;
  fromCoordinates(ws_, piv, ws_.ib_w.data(), ws_.u);
  for (int b = 0; b < 2 * p + 1; ++b) {
    if (ws_.ib_block_c0[b] != n || b == identity_block) continue;
    for (int sl = ws_.ib_block_first[b]; sl < ws_.ib_block_first[b + 1]; ++sl) {
      const int g = ws_.ib_slot_row[sl];
      ws_.ib_wrow[sl] = ws_.rowDot(g, ws_.u) - ws_.rows[g].target();
    }
  }
}

bool ActiveSearch::certifyHierarchical(int identity_block, int& release) {
  const int p = ws_.levels;
  const auto& X = ws_.ib_X;
  const auto& y = ws_.ib_y;
  auto& z = ws_.ib_z;
  const int piv = ws_.ib_pivots;
  release = -1;
  for (int k = 0; k < p; ++k) ws_.level_lambda[k].setZero();
  const int stages = this->stages();
  for (int k = 0; k < stages; ++k) {
    current_level_ = k;
    Eigen::VectorXd* lambda = k < p ? &ws_.level_lambda[k] : nullptr;
    const int last_hard = preBlock(k);  // blocks 0..last_hard are the stage's hard rows
    if (k == p) {
      z.head(piv) = -y.head(piv);  // objective 1/2 ||u||^2
    } else if (ownBlock(k) == identity_block) {
      const double c = ws_.identity_coef[k];
      for (const int g : ws_.blocks[identity_block].rows) (*lambda)[g] = c * ws_.u[ws_.rows[g].bound_var] - ws_.rows[g].lb;
      z.head(piv) = -c * (c * y.head(piv) - ws_.ib_t.head(piv));
    } else {
      // Own rows: lambda = w (eq. 38); their gradient -sum w_i a_i, in
      // coordinates zero on the block's own columns (least squares).
      const int b = ownBlock(k);
      const int first = ws_.ib_block_first[b], m = ws_.ib_block_first[b + 1] - first;
      const int c0 = ws_.ib_block_c0[b];
      for (int i = 0; i < m; ++i) {
        const int g = ws_.ib_slot_row[first + i];
        const double w = ws_.ib_wrow[first + i];
        (*lambda)[g] = w;
        if (wrongSign(g, w)) return false;
      }
      if (ws_.ib_block_nrows[b] == 0) continue;  // exact rows: zero multipliers above
      if (c0 == ws_.n) {
        // No column of its own (its rows have no coordinates, factorHierarchical):
        // the gradient -sum w_i a_i in variable space, then in coordinates.
        auto& gvar = ws_.scratch_n;
        gvar.setZero();
        for (int i = 0; i < m; ++i) ws_.addRowTo(ws_.ib_slot_row[first + i], -ws_.ib_wrow[first + i], gvar);
        toCoordinates(ws_, piv, gvar.data(), z.data());
      } else {
        z.head(c0).setZero();
        for (int i = 0; i < m; ++i) z.head(c0).noalias() -= ws_.ib_wrow[first + i] * X.row(first + i).head(c0).transpose();
      }
    }
    // Eq. (39) hierarchically, from the last hard block up.
    double worst = 0.0;
    for (int b = last_hard; b >= 0; --b) {
      const int first = ws_.ib_block_first[b], m = ws_.ib_block_first[b + 1] - first;
      if (m == 0 || b == identity_block) continue;
      const int c0 = ws_.ib_block_c0[b], r = ws_.ib_block_r[b];
      auto lam = ws_.ib_s.head(m);
      if (c0 == ws_.n) {
        // No column of its own: its rows take no share (minimum-norm lambda = 0).
        for (int i = 0; i < m; ++i)
          if (lambda) (*lambda)[ws_.ib_slot_row[first + i]] = 0.0;
        continue;
      }
      if (ws_.ib_block_nrows[b] == 0) {
        for (int i = m - 1; i >= 0; --i) {
          const int sl = first + i, pv = c0 + i;
          lam[i] = z[pv] / X(sl, pv);
          z.segment(c0, i).noalias() -= lam[i] * X.row(sl).segment(c0, i).transpose();
        }
      } else {
        // Minimum-norm lambda_b = Q [R^-T mu; 0] (N rows of a block take no share).
        auto C = blockQr(ws_, b);
        lam.head(r) = z.segment(c0, r);
        C.topLeftCorner(r, r).transpose().triangularView<Eigen::Lower>().solveInPlace(lam.head(r));
        lam.tail(m - r).setZero();
        applyQ(ws_, b, lam, false);
      }
      for (int i = 0; i < m; ++i) z.head(c0).noalias() -= lam[i] * X.row(first + i).head(c0).transpose();
      for (int i = 0; i < m; ++i) {
        const int g = ws_.ib_slot_row[first + i];
        if (lambda) (*lambda)[g] = lam[i];
        if (!wrongSign(g, lam[i])) continue;
        // After the sign (most rows stop there): a row beyond its bound keeps its frozen slack.
        if (!heldAtBound(g, ws_.rowDot(g, ws_.u))) continue;
        const RowInfo& r_info = ws_.rows[g];
        bool needed = false;  // lexicographic rule, as wrongSignMultiplier
        for (int lv = r_info.level + 1; lv < k && !needed; ++lv) needed = levelNeedsRow(lv, g, kCertifyNeedShare);
        const double how_wrong = std::abs(lam[i]) / std::max(r_info.norm, 1e-300);
        if (!needed && how_wrong > worst) {
          worst = how_wrong;
          release = g;
        }
      }
    }
    if (release >= 0) return false;
  }
  return true;
}

}  // namespace hqp::detail
