#include "workspace.hpp"

#include <algorithm>
#include <cmath>

#include "column_dots.hpp"

namespace hqp::detail {

namespace {

/// A capacity that covers `needed`: exact at the first sizing (a fixed layout
/// keeps the buffers, and the equality path's strides, of its own size), with
/// headroom when it has to grow: a row count that creeps up (collision pairs
/// coming into range one by one) does not reallocate at every new maximum.
int grownCapacity(int needed, int current) {
  if (needed <= current) return current;
  return current == 0 ? needed : needed + needed / 4 + 8;
}

}  // namespace

bool Workspace::resize(const Problem& p) {
  const int L = static_cast<int>(p.levels.size());
  bool same = (p.n == n && L == levels);
  if (same)
    for (int k = 0; k < L; ++k) same = same && (level_rows[k] == p.levels[k].rows());
  if (same) return false;

  // Same n and number of levels, other row counts (rows appeared/disappeared):
  // the buffers are kept, and grown only when a count exceeds their capacity,
  // so that rows coming and going do not allocate (nor touch fresh pages: a
  // pre block's W alone is capacity^2 doubles). The time warm start memory is kept too.
  const bool layout_kept = (p.n == n && L == levels);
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

  if (!layout_kept) {
    cap_total = 0;
    cap_level.assign(L, 0);
    identity_coef.assign(L, 0.0);
    level_inequalities.assign(L, 0);
    level_ratio_kernel.assign(L, kRatioRowLoop);
    identity_target.resize(L);
    for (auto& t : identity_target) t.resize(n);
    seen.resize(n);
    Y.resize(n, n);
    var_of_col.resize(n);
    col_of_var.resize(n);
    blocks.assign(2 * L + 1, Block{});
    for (Block& B : blocks) B.L.resize(n, n + 1);  // one spare column for appendHardRow
    u.resize(n);
    u_previous.setZero(n);
    ustar.resize(n);
    d.resize(n);
    g.resize(n);
    yseg.resize(n);
    scratch_n.resize(n);
    sres.resize(n);
    damp.resize(n, n);
    hV.resize(n, n);
    hT.resize(n, n);
    hXV.resize(n, n);
    hXVT.resize(n, n);
    htau.resize(n);
    lrow_of.resize(n + 1);
    memory.assign(2 * L + 1, {});
    memory_valid = false;
    // Packets cover any segment [c0, n) of a column buffer without reading past it.
    eq_ld = (n + 2 * kEqLanes - 2) / kEqLanes * kEqLanes;  // >= n + kEqLanes - 1
    eq_V.setZero(eq_ld, n);
    eq_tau.resize(n);
    eq_T.setZero(static_cast<Eigen::Index>(n) * eq_ld);
    eq_d.setZero(eq_ld);
    eq_w.setZero(eq_ld);
    eq_XV.setZero(static_cast<Eigen::Index>(std::max(n, 1)) * 4 * kEqLanes);
    eq_ftau.setZero(n);
    eq_y.setZero(eq_ld);
    ib_block_first.resize(2 * L + 2);
    ib_block_c0.resize(2 * L + 1);
    ib_block_r.resize(2 * L + 1);
    ib_block_nrows.resize(2 * L + 1);
    ib_qr_tau.resize(n);
    ib_V.resize(n, n);
    ib_tau.resize(n);
    ib_var_of_col.resize(n);
    ib_col_of_var.resize(n);
    ib_y.resize(n);
    ib_z.resize(n);
    ib_w.resize(n);
    ib_t.resize(n);
    ib_P.resize(kEqLanes * static_cast<Eigen::Index>(n));
    level_lambda.resize(L);
    level_lambda_valid.assign(L, 0);
    result.u.resize(n);
    result.w.resize(L);
    result.active.resize(L);
    result.lambda.resize(L);
    result.stage_iterations.assign(L + 1, 0);
    result.message.reserve(256);
  }

  // Buffers sized by row counts: by capacity.
  const int old_total = cap_total;
  cap_total = grownCapacity(std::max(total, 1), cap_total);
  bool grown = cap_total != old_total;
  for (int k = 0; k < L; ++k) {
    const int c = grownCapacity(std::max(level_rows[k], 1), cap_level[k]);
    grown = grown || c != cap_level[k];
    cap_level[k] = c;
  }
  rows.reserve(cap_total);
  rows.assign(total, RowInfo{});
  if (grown) {
    int cap_max_level = 0;
    for (int c : cap_level) cap_max_level = std::max(cap_max_level, c);
    const int cap_block_rows = std::max(cap_max_level, cap_total);
    A.resize(cap_total, n);
    // (+8: a packet of 8 rows read from any row of a level stays inside)
    bnd_var.assign(cap_total + 8, 0);
    bnd_coef.setZero(cap_total + 8);
    bnd_lb.setZero(cap_total + 8);
    bnd_ub.setZero(cap_total + 8);
    bnd_norm.setZero(cap_total + 8);
    for (int b = 0; b < 2 * L + 1; ++b) {
      // Own blocks hold at most their level's rows; pre blocks hold rows of
      // higher levels, and may also receive rows that add no rank (duplicates
      // of active rows, within the tolerances): sized for every row of the
      // problem (the final block too).
      const bool own = (b % 2 == 1) && b < 2 * L;
      const int cap = own ? cap_level[b / 2] : cap_total;
      blocks[b].rows.reserve(cap);
      if (blocks[b].W.rows() < cap) blocks[b].W.resize(cap, cap);
    }
    hh_essential.resize(std::max(n, cap_block_rows) + 2);
    hh_work.resize(std::max(n, cap_block_rows) + 1);
    res.resize(cap_block_rows);
    own_t.resize(cap_block_rows);
    own_res.resize(cap_block_rows);
    lam_rows.resize(cap_block_rows);
    D.resize(cap_block_rows + 1, n);
    hX.resize(cap_block_rows + 2, n);
    nrows.reserve(cap_block_rows + 1);
    scratch_rows.reserve(cap_total + 1);
    scratch_values.reserve(cap_total + 1);
    // Row ids carry the remembered rows across a change of row counts.
    for (auto& m : memory) m.reserve(std::max(n, cap_max_level) + 1);
    // Packets cover any range of rows [a, total) of eq_M without reading past it
    // (its padding rows are never read as results: equality_fast_path.cpp).
    eq_ldr = (cap_total + 2 * kEqLanes - 2) / kEqLanes * kEqLanes;
    eq_M.setZero(eq_ldr, n);
    eq_rn.setZero(cap_max_level + kEqLanes);
    prep_norm2.setZero(cap_max_level + 1);
    prep_count.setZero(cap_max_level + 1);
    prep_dense_rows.assign(cap_max_level + 1, 0);
    eq_S.setZero(cap_total, eq_ld);
    eq_b.setZero(cap_total + kEqLanes);
    eq_f.setZero(cap_total + kEqLanes);
    eq_F.setZero(cap_total, n);
    eq_lrow.assign(cap_total, 0);
    eq_X.setZero(static_cast<Eigen::Index>(cap_max_level + 2 * kEqLanes) * (n + 1));
    const int max_slots = std::max(cap_total, n);
    ib_X.resize(max_slots, n);
    ib_C.resize(static_cast<Eigen::Index>(max_slots) * n);
    ib_s.resize(max_slots);
    ib_wrow.resize(max_slots);
    ib_slot_row.resize(max_slots);
    ib_slot_block.resize(max_slots);
    for (int k = 0; k < L; ++k) level_lambda[k].setZero(cap_total);
  }
  // The result's vectors have the problem's sizes (Eigen reallocates a vector
  // whose size changes: the levels whose row counts changed, and lambda of the
  // levels below them).
  for (int k = 0; k < L; ++k) {
    result.w[k].resize(level_rows[k]);
    result.active[k].reserve(cap_level[k]);
    result.lambda[k].resize(level_offset[k + 1]);
  }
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
  columnDots(Y.rightCols(nf), A.row(gi).transpose(), out);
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
