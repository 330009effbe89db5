// Building and updating the blocks of the HCOD (paper Sec. V and IX).
#pragma once

#include "workspace.hpp"

namespace hqp::detail {

/// A QR from the left (buildBlock's, and the equality path's last level) is kept
/// only when every pivot is this many times above the rank threshold (times the
/// block's largest row norm); otherwise the row-wise reduction decides the rank
/// as everywhere else (the pivots of the two differ).
inline constexpr double kLeftQrPivotMargin = 1e3;

/// Decomposes block b from scratch, its columns starting at c0: the rows'
/// coordinates in Y[:, c0:] are reduced row by row with Householder
/// reflections applied on the right of Y (eq. 19), rows whose remaining part
/// is below the rank threshold become N rows and are folded into L by Givens
/// rotations on the left (W_b).
/// With drop_dependent, rows that add no rank are taken out of the block
/// (their RowInfo::block is reset) instead of becoming N rows.
/// A block with at least as many rows as free columns and clear pivots is
/// instead decomposed by a QR from the left, Y's free columns only reversed
/// (decomposition.cpp, factorizeByLeftQr).
void buildBlock(Workspace& ws, int b, int c0, double rank_threshold, bool drop_dependent = false);

/// Appends global row g to block b (eq. 19 updated, not recomputed): one
/// Householder reflection on the columns after the block if the row adds rank,
/// else r Givens rotations folding it into L. Blocks after b become invalid.
/// With require_rank, a row that would not add rank is not appended (returns false).
bool appendRow(Workspace& ws, int b, int g, double rank_threshold, bool require_rank = false);

/// Appends the hard row g to block pre while block own = pre + 1 (the last
/// one) is kept: the row's part in own's columns and beyond is compressed into
/// own's first column by a Householder reflection (beyond own) and Givens
/// rotations (inside own); that column passes to pre and own's L stays lower
/// triangular (its last row turns into an N row when own had no free column
/// left). Falls back to rebuilding own when own loses rank elsewhere.
/// With require_rank, a row that would not add rank is not appended (returns false).
/// own_t_kept (optional, pointing to true): ws.own_t holds own's W_L^T (e - A u)
/// (ActiveSearch::solveLevel); it is rotated here along with W's columns, and
/// *own_t_kept is cleared when own is refactorised instead.
bool appendHardRow(Workspace& ws, int pre, int own, int g, double rank_threshold, bool require_rank = false,
                   bool* own_t_kept = nullptr);

/// Removes the row at position pos (in block b's row order). The remaining rows
/// live in the block's own r columns, so the block is refactorised inside them
/// (O(m r^2 + n r^2)); earlier blocks are untouched. Blocks after b become invalid.
void removeRow(Workspace& ws, int b, int pos, double rank_threshold);

/// After removeRow lowered block b's rank by one, Y's column blockEnd(b) is
/// orthogonal to the rows of blocks <= b. Blocks b+1..last are updated for it
/// instead of being refactorised (O(n r + m^2) per block): the first block
/// whose dependent rows reach into the column takes it as its first column
/// and one of those rows as its first L row; a block that does not need it
/// passes it on by plane rotations; otherwise it joins the free columns.
void passFreedColumn(Workspace& ws, int b, int last, double rank_threshold);

/// Rebuilds blocks first..last from scratch, each starting where the previous ends.
void rebuildBlocks(Workspace& ws, int first, int last, double rank_threshold);

/// First column after block b.
inline int blockEnd(const Workspace& ws, int b) { return ws.blocks[b].c0 + ws.blocks[b].r; }

}  // namespace hqp::detail

namespace hqp::detail {
/// Consistency of blocks 0..last with the rows they hold: the largest error of
/// A_b Y[:, c0_b:] = [W_b,L L_b  0] over all rows, and of Y^T Y = I. For tests.
double decompositionError(const Workspace& ws, int last);
}  // namespace hqp::detail
