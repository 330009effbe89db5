#include "workspace.hpp"

#include <algorithm>
#include <cmath>

namespace hqp::detail {

bool Workspace::resize(const Problem& p) {
  const int L = static_cast<int>(p.levels.size());
  bool same = (p.n == n && L == levels);
  if (same)
    for (int k = 0; k < L; ++k) same = same && (level_rows[k] == p.levels[k].rows());
  if (same) return false;

  const bool layout_kept = (p.n == n && L == levels);  // rows may have appeared/disappeared
  n = p.n;
  levels = L;
  level_rows.resize(L);
  level_offset.assign(L + 1, 0);
  int max_level_rows = 0;
  for (int k = 0; k < L; ++k) {
    level_rows[k] = p.levels[k].rows();
    level_offset[k + 1] = level_offset[k] + level_rows[k];
    max_level_rows = std::max(max_level_rows, level_rows[k]);
  }
  const int total = level_offset[L];
  rows.assign(total, RowInfo{});
  A.resize(std::max(total, 1), n);

  identity_coef.assign(L, 0.0);
  identity_target.resize(L);
  for (auto& t : identity_target) t.resize(n);
  seen.resize(n);
  Y.resize(n, n);
  var_of_col.resize(n);
  col_of_var.resize(n);
  blocks.assign(2 * L + 1, Block{});
  for (int b = 0; b < 2 * L + 1; ++b) {
    // Own blocks hold at most their level's rows; pre blocks hold rows of
    // higher levels, full rank, so at most n (a cap we also give the final block).
    const bool own = (b % 2 == 1) && b < 2 * L;
    // Pre blocks may also receive rows that add no rank (duplicates of active
    // rows, within the tolerances): size them for every row of the problem.
    const int cap = own ? std::max(1, level_rows[b / 2]) : std::max(1, total);
    blocks[b].rows.reserve(cap);
    blocks[b].W.resize(cap, cap);
    blocks[b].L.resize(n, n + 1);  // one spare column for appendHardRow
  }
  const int max_block_rows = std::max({max_level_rows, total, 1});
  u.resize(n);
  ustar.resize(n);
  d.resize(n);
  g.resize(n);
  yseg.resize(n);
  scratch_n.resize(n);
  hh_essential.resize(std::max(n, max_block_rows) + 2);
  hh_work.resize(std::max(n, max_block_rows) + 1);
  res.resize(max_block_rows);
  sres.resize(n);
  lam_rows.resize(max_block_rows);
  D.resize(max_block_rows + 1, n);
  damp.resize(n, n);
  hV.resize(n, n);
  hT.resize(n, n);
  hXV.resize(n, n);
  hX.resize(max_block_rows + 2, n);
  htau.resize(n);
  lrow_of.resize(n + 1);
  nrows.reserve(max_block_rows + 1);
  scratch_rows.reserve(total + 1);

  if (!layout_kept) {
    memory.assign(2 * L + 1, {});
    memory_valid = false;
  }
  // Row ids carry the remembered rows across a change of row counts.
  for (auto& m : memory) m.reserve(std::max(n, max_level_rows) + 1);

  // Packets cover any segment [c0, n) of a column buffer, and any range of rows
  // [a, total) of eq_M, without reading past the buffers.
  eq_ld = (n + 2 * kEqLanes - 2) / kEqLanes * kEqLanes;  // >= n + kEqLanes - 1
  eq_ldr = (total + 2 * kEqLanes - 2) / kEqLanes * kEqLanes;
  eq_M.setZero(eq_ldr, n);
  eq_V.setZero(eq_ld, n);
  eq_tau.resize(n);
  eq_T.setZero(static_cast<Eigen::Index>(n) * eq_ld);
  eq_rn.setZero(max_level_rows + kEqLanes);
  eq_d.setZero(eq_ld);
  eq_w.setZero(eq_ld);
  eq_XV.setZero(static_cast<Eigen::Index>(std::max(n, 1)) * 4 * kEqLanes);
  eq_S.setZero(std::max(total, 1), eq_ld);
  eq_b.setZero(std::max(total, 1) + kEqLanes);
  eq_f.setZero(std::max(total, 1) + kEqLanes);
  eq_F.setZero(std::max(total, 1), n);
  eq_ftau.setZero(n);
  eq_y.setZero(eq_ld);
  eq_lrow.assign(std::max(total, 1), 0);
  const int max_slots = std::max(total, n);
  ib_X.resize(max_slots, n);
  ib_block_first.resize(2 * L + 2);
  ib_block_c0.resize(2 * L + 1);
  ib_block_r.resize(2 * L + 1);
  ib_block_nrows.resize(2 * L + 1);
  ib_C.resize(static_cast<Eigen::Index>(max_slots) * n);
  ib_qr_tau.resize(n);
  ib_s.resize(max_slots);
  ib_wrow.resize(max_slots);
  ib_V.resize(n, n);
  ib_tau.resize(n);
  ib_var_of_col.resize(n);
  ib_col_of_var.resize(n);
  ib_slot_row.resize(max_slots);
  ib_slot_block.resize(max_slots);
  ib_y.resize(n);
  ib_z.resize(n);
  ib_w.resize(n);
  ib_t.resize(n);
  ib_P.resize(kEqLanes * static_cast<Eigen::Index>(n));
  level_lambda_valid.assign(L, 0);
  scratch_values.reserve(total + 1);
  level_lambda.resize(L);
  for (int k = 0; k < L; ++k) level_lambda[k].setZero(level_offset[k + 1]);
  result.u.resize(n);
  result.w.resize(L);
  result.active.resize(L);
  result.lambda.resize(L);
  for (int k = 0; k < L; ++k) {
    result.w[k].resize(level_rows[k]);
    result.active[k].reserve(level_rows[k]);
    result.lambda[k].resize(level_offset[k + 1]);
  }
  result.message.reserve(256);
  return true;
}

void Workspace::rowCoordinates(int gi, int c0, RowRef out) const {
  const RowInfo& r = rows[gi];
  const int nf = n - c0;
  if (r.bound_var >= 0) {
    out = r.bound_coef * Y.row(r.bound_var).tail(nf);
    return;
  }
  if (y_permutation) {
    for (int c = 0; c < nf; ++c) out[c] = A(gi, var_of_col[c0 + c]);
    return;
  }
  out.noalias() = A.row(gi) * Y.rightCols(nf);
}

void Workspace::resetBasis() {
  Y.setIdentity();
  for (int j = 0; j < n; ++j) var_of_col[j] = col_of_var[j] = j;
  y_permutation = true;
}

void Workspace::swapBasisColumns(int c1, int c2) {
  if (c1 == c2) return;
  const int v1 = var_of_col[c1], v2 = var_of_col[c2];
  Y(v1, c1) = 0.0;
  Y(v2, c2) = 0.0;
  Y(v1, c2) = 1.0;
  Y(v2, c1) = 1.0;
  var_of_col[c1] = v2;
  var_of_col[c2] = v1;
  col_of_var[v1] = c2;
  col_of_var[v2] = c1;
}

}  // namespace hqp::detail
