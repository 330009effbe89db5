// Building and updating the blocks of the HCOD (paper Sec. V and IX).
#pragma once

#include "workspace.hpp"

namespace hqp::detail {

/// Decomposes block b from scratch, its columns starting at c0: the rows'
/// coordinates in Y[:, c0:] are reduced row by row with Householder
/// reflections applied on the right of Y (eq. 19), rows whose remaining part
/// is below the rank threshold become N rows and are folded into L by Givens
/// rotations on the left (W_b).
void buildBlock(Workspace& ws, int b, int c0, double rank_threshold);

/// Appends global row g to block b (eq. 19 updated, not recomputed): one
/// Householder reflection on the columns after the block if the row adds rank,
/// else r Givens rotations folding it into L. Blocks after b become invalid.
void appendRow(Workspace& ws, int b, int g, double rank_threshold);

/// Removes the row at position pos (in block b's row order). The remaining rows
/// live in the block's own r columns, so the block is refactorised inside them
/// (O(m r^2 + n r^2)); earlier blocks are untouched. Blocks after b become invalid.
void removeRow(Workspace& ws, int b, int pos, double rank_threshold);

/// Rebuilds blocks first..last from scratch, each starting where the previous ends.
void rebuildBlocks(Workspace& ws, int first, int last, double rank_threshold);

/// First column after block b.
inline int blockEnd(const Workspace& ws, int b) { return ws.blocks[b].c0 + ws.blocks[b].r; }

}  // namespace hqp::detail
