// Internal state of the HCOD solver: every buffer, sized once per problem
// layout so that a warm-started solve does not allocate.
//
// The hierarchized complete orthogonal decomposition (paper Sec. V, eq. 16-23)
// of the active rows is stored as one orthogonal basis Y (n x n, explicit) and
// an ordered list of blocks. Block b owns the columns [c0, c0 + r) of Y; its
// m active rows satisfy
//     A_b Y = W_b H_b,   H_b = [ M_b  L_b  0 ]   (r "L rows", L_b lower triangular)
//                              [ N_b  0    0 ]   (m - r "N rows": dependent rows)
// with W_b orthogonal (m x m, columns 0..r-1 for the L rows). Blocks come in
// priority order: for level k, block 2k ("pre") holds rows of higher levels that
// became active while level k was searched (hard constraints, full rank), and
// block 2k+1 ("own") holds level k's own active rows (least squares, eq. 40-43).
// Block 2p ("final pre") serves the last, minimum-norm stage.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hqp/options.hpp"
#include "hqp/problem.hpp"
#include "hqp/result.hpp"

namespace hqp::detail {

/// Packet width (doubles) of the equality fast path's kernels (its buffers are padded to it)
/// and of the implicit replay's row packets.
inline constexpr int kEqLanes = 8;

/// A row of a column-major matrix (inner stride = number of rows).
using RowRef = Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>>;

/// One row of the problem, flattened over the levels.
struct RowInfo {
  int level = 0;
  int row = 0;           ///< index inside its level
  int bound_var = -1;    ///< >= 0: the row is coef * e_var^T (a simple bound)
  double bound_coef = 0;
  double norm = 0;       ///< ||a_i||
  double lb = 0, ub = 0;
  bool equality = false;
  int block = -1;        ///< block holding the row, -1 when inactive
  signed char side = 0;  ///< when active: -1 lower, +1 upper, 0 equality
  double target() const { return side < 0 ? lb : ub; }
};

struct Block {
  int c0 = 0;  ///< first column of Y owned by the block
  int r = 0;   ///< rank: number of L rows and of owned columns
  /// Own block of a scaled-identity level (c u = t on every variable: posture,
  /// velocity minimisation). Its COD is trivial — J Z = c Z — so it is not
  /// stored: W = Y, L = c I, and the block owns every remaining column.
  bool identity = false;
  std::vector<int> rows;  ///< global row indices, in the row order of W
  Eigen::MatrixXd W;      ///< capacity x capacity; top-left m x m used
  /// W is exactly the m x m identity (no dependent row was folded and no rotation touched it:
  /// pre blocks of hard rows and most task blocks). Set by every write of W in decomposition.cpp;
  /// the products with W (targets, multipliers, a freed column) are then skipped.
  bool w_identity = false;
  Eigen::MatrixXd L;      ///< capacity x capacity; top-left r x r used (lower triangular)
  int m() const { return static_cast<int>(rows.size()); }
};

/// Active set of one level remembered for the time warm start (Sec. XI).
struct RememberedRow {
  int level = 0;
  std::int64_t id = 0;  ///< row id (Level::row_ids) or index
  signed char side = 0;
};

class Workspace {
 public:
  // --- layout ---
  int n = 0;
  int levels = 0;
  std::vector<int> level_offset;   ///< first global row of each level (size levels + 1)
  std::vector<int> level_rows;     ///< layout the buffers were sized for
  /// Row capacity of the buffers (all rows; per level): row counts may change
  /// from solve to solve without reallocation up to these (resize()).
  int cap_total = 0;
  std::vector<int> cap_level;
  std::vector<RowInfo> rows;
  const Problem* problem = nullptr;
  /// Every row of the problem, stacked level after level, row-major (copied by
  /// each solve): the search reads rows, and a column-major A makes each row a
  /// strided access. Rows with one non-zero (simple bounds, RowInfo::bound_var)
  /// are not copied: every reader of A takes their bound_var and bound_coef.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> A;
  /// prepareRows' scratch, one entry per row of a level: squared norms, non-zero
  /// counts (as doubles: the pass over the columns is then one vector type), and
  /// the indices of the rows to copy.
  Eigen::VectorXd prep_norm2;
  Eigen::VectorXd prep_count;
  std::vector<int> prep_dense_rows;

  /// Per level: c when the level is c I u = t (all variables, equalities), else 0;
  /// and t in variable order.
  std::vector<double> identity_coef;
  std::vector<Eigen::VectorXd> identity_target;
  std::vector<char> seen;  ///< scratch for the detection
  /// Per level: its number of inequality rows (the ratio test skips levels without any).
  std::vector<int> level_inequalities;
  /// Per level with inequalities, how the ratio test takes it (RatioKernel): 8 rows at a time
  /// (ratio_test_bounds.hpp) when every row is a simple bound (joint limits) or every row is
  /// dense (short rows only), from these copies, indexed by global row and filled by
  /// prepareRows for such levels only: a bound's variable and coefficient, every row's bounds
  /// and norm.
  enum RatioKernel : char { kRatioRowLoop = 0, kRatioBounds = 1, kRatioDense = 2 };
  std::vector<char> level_ratio_kernel;
  std::vector<std::int32_t> bnd_var;
  Eigen::VectorXd bnd_coef, bnd_lb, bnd_ub, bnd_norm;

  // --- decomposition ---
  Eigen::MatrixXd Y;
  /// Y is a permutation matrix (the search starts from Y = I): Y(var_of_col[c], c) = 1.
  /// While it holds, simple-bound rows are decomposed by column swaps (exact,
  /// O(n)) and a row's coordinates are a gather; the first reflection or
  /// rotation applied to Y ends it.
  bool y_permutation = false;
  std::vector<int> var_of_col, col_of_var;
  void resetBasis();  ///< Y = I
  void swapBasisColumns(int c1, int c2);  ///< while y_permutation
  std::vector<Block> blocks;  ///< 2 * levels + 1
  int num_blocks_used = 0;    ///< blocks 0..num_blocks_used-1 are decomposed

  // --- iterates and scratch ---
  Eigen::VectorXd u, ustar, d, g, yseg, scratch_n, hh_essential, hh_work;
  /// The last optimum remembered with the active sets (time warm start): where
  /// the implicit replay's guesses look for the first row crossed.
  Eigen::VectorXd u_previous;
  Eigen::VectorXd res, sres, lam_rows;
  /// W_L^T (e - A u) of the current stage's own block (its first r entries,
  /// one per L row), kept up to date across the steps and hard-row
  /// activations of a search so that computeTarget skips the residuals and the
  /// product with W (ActiveSearch::solveLevel).
  Eigen::VectorXd own_t;
  /// e - A u of the current stage's own rows at ws.u, left by the multiplier
  /// test of a full step for the next iteration's computeTarget when the row it
  /// releases is not an own row (u and own's rows are then unchanged).
  Eigen::VectorXd own_res;
  /// Coordinates of a block's rows while it is built; row-major: the
  /// reduction works row by row (eq. 19).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> D;
  Eigen::MatrixXd damp;  ///< r x r buffer for the damped solve
  Eigen::MatrixXd hV, hT, hXV, hXVT, hX;  ///< reflections of a block being factorised (compact WY)
  Eigen::VectorXd htau;
  std::vector<int> lrow_of, nrows, scratch_rows;

  /// Multipliers of each level's problem at the end of its search (as Result::lambda),
  /// used for the lexicographic release rule of lower levels.
  std::vector<Eigen::VectorXd> level_lambda;
  std::vector<char> level_lambda_valid;
  std::vector<double> scratch_values;

  // --- equality-only fast path (equality_fast_path.cpp) ---
  /// Stacked rows, reduced in place, column-major (eq_ldr x n): the products
  /// with the rows of the levels below run on packets of 8 rows. eq_ldr >=
  /// total + 7; the rows beyond total are padding (never read as results).
  int eq_ldr = 0;
  Eigen::MatrixXd eq_M;
  /// Stride of the column buffers (V, T rows, y): >= n + 7, so that a segment
  /// [c0, n) is covered by whole 8-double packets; the padding is kept zero.
  int eq_ld = 0;
  Eigen::MatrixXd eq_V;   ///< Householder vectors, one per coordinate (eq_ld x n, rows >= n zero)
  Eigen::VectorXd eq_tau;
  /// Compact-WY T of every level, by rows (n rows of stride eq_ld): level k's
  /// block at rows and columns [c0, c0 + r).
  Eigen::VectorXd eq_T;
  Eigen::VectorXd eq_rn;  ///< squared norms of the level's rows beyond the current pivot (rows + 8)
  Eigen::VectorXd eq_d, eq_w;  ///< scratch of the WY products (eq_ld)
  Eigen::VectorXd eq_XV;  ///< scratch: X V and (X V) T of two packets of rows (2 n packets each)
  /// Per level, its rows in W order (L rows, then N rows; row o + q of the level's
  /// range): the coordinates on the level's own columns, folded (row-major, total x eq_ld).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> eq_S;
  Eigen::VectorXd eq_b;   ///< stacked targets, then each level's e_k - M_k y_{<k} (total + 8)
  Eigen::VectorXd eq_f;   ///< per level, f = V^T (e_k - M_k y_{<k}) in W order, folded (total + 8)
  Eigen::MatrixXd eq_F;   ///< per level, column c0 + p: the N-row part of the fold reflection p
  Eigen::VectorXd eq_ftau;
  Eigen::VectorXd eq_y;   ///< y, then u (eq_ld, zero beyond the rank)
  std::vector<int> eq_lrow;  ///< per level, its rows in W order: L rows (offset + p), then N rows
  int eq_rank = 0;
  /// The last level's coordinates and targets for its QR from the left
  /// (lastLevelByLeftQr): column-major, nf + 1 columns of a stride that covers
  /// a packet from any of the level's rows, zero beyond them.
  Eigen::VectorXd eq_X;
  /// Coordinates [0, eq_reflected) carry the levels' reflections (V, T); those
  /// beyond, up to eq_rank, are the last level's, solved by its left QR.
  int eq_reflected = 0;

  // --- implicit-basis replay (implicit_replay.cpp) ---
  /// The remembered active set factorised with Y kept implicit,
  /// Y = P H_0 H_1 ... H_{n-1}: P a permutation (bound rows met before any
  /// reflection move their variable's column), H_p the reflection of pivot p
  /// (none where ib_tau[p] is 0). Active row s of the block order
  /// ("slot" s, pivot s) then has coordinates a_s^T Y = [ib_X(s, 0..s), 0, ...]:
  /// the stacked active rows are A_act = [X 0] Y^T with X lower triangular.
  /// max(rows, n) x n (with N rows, the priority-order factorisation has more slots than pivots)
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> ib_X;
  Eigen::MatrixXd ib_V;          ///< column p, rows p+1..n-1: essential part of H_p's vector
  Eigen::VectorXd ib_tau;  ///< 0: no reflection at that pivot
  std::vector<int> ib_var_of_col, ib_col_of_var;
  std::vector<int> ib_slot_row, ib_slot_block;  ///< global row of each slot; its block (bounds-first order)
  /// Priority-order factorisation with N rows (implicit_replay_hierarchical.cpp):
  /// per block its first slot (size blocks + 1), first column, rank and N-row
  /// count; the QR of a block with N rows (column-major, at its first slot's
  /// offset) and its reflections' tau (by column).
  std::vector<int> ib_block_first, ib_block_c0, ib_block_r, ib_block_nrows;
  int ib_pivots = 0;
  Eigen::VectorXd ib_C, ib_qr_tau;
  Eigen::VectorXd ib_s, ib_wrow;  ///< a block's right-hand side / multipliers; each slot's residual
  Eigen::VectorXd ib_y, ib_z, ib_w;  ///< coordinates of u, of a gradient; scratch (n)
  Eigen::VectorXd ib_t;  ///< Y^T t, t the identity level's target
  Eigen::VectorXd ib_P;  ///< a packet of kEqLanes rows being factorised, by columns (kEqLanes n)

  // --- time warm start memory: pre and own rows of every level, final pre ---
  std::vector<std::vector<RememberedRow>> memory;  ///< size 2 * levels + 1
  bool memory_valid = false;

  // --- counters of the current solve ---
  int iterations = 0;
  int degenerate_steps = 0;
  double t_decomposition = 0, t_warm = 0;

  Result result;

  /// Sizes every buffer for the problem's layout. Returns true when the layout
  /// changed (the time warm start memory is then dropped).
  bool resize(const Problem& problem);

  // Row access, cheap for simple bounds. Inline: the ratio test and the
  // multiplier tests call them once per row and iteration.
  double rowDot(int g, const Eigen::VectorXd& x) const {
    const RowInfo& r = rows[g];
    if (r.bound_var >= 0) return r.bound_coef * x[r.bound_var];
    return A.row(g).dot(x);
  }
  /// out += alpha * a_g^T
  void addRowTo(int g, double alpha, Eigen::VectorXd& out) const {
    const RowInfo& r = rows[g];
    if (r.bound_var >= 0) {
      out[r.bound_var] += alpha * r.bound_coef;
      return;
    }
    out.noalias() += alpha * A.row(g).transpose();
  }
  /// out = a_g^T Y[:, c0:]
  void rowCoordinates(int g, int c0, RowRef out) const;
  /// out[i] = a_g^T x for the first m rows g of block_rows; out -= sum_i
  /// coef[i] a_g. When those rows are kDenseRunFrom or more consecutive rows
  /// of A, none of them a simple bound (a dense level's block, e.g. a posture
  /// level's 200 rows), each is one matrix-vector product on A's slice
  /// instead of m calls of rowDot or addRowTo (hqp-bench's scale-100, whose
  /// last level is such a block of 100 rows: 555 -> 543 us per solve).
  void rowProducts(const std::vector<int>& block_rows, int m, const Eigen::VectorXd& x,
                   Eigen::Ref<Eigen::VectorXd> out) const {
    const int first = denseRun(block_rows, m);
    if (first >= 0) {
      out.noalias() = A.middleRows(first, m) * x;
      return;
    }
    for (int i = 0; i < m; ++i) out[i] = rowDot(block_rows[i], x);
  }
  void subtractRows(const std::vector<int>& block_rows, int m, const Eigen::Ref<const Eigen::VectorXd>& coef,
                    Eigen::VectorXd& out) const {
    const int first = denseRun(block_rows, m);
    if (first >= 0) {
      out.noalias() -= A.middleRows(first, m).transpose() * coef;
      return;
    }
    for (int i = 0; i < m; ++i) addRowTo(block_rows[i], -coef[i], out);
  }
  /// The first of block_rows' m rows when they form such a dense run, else -1.
  int denseRun(const std::vector<int>& block_rows, int m) const {
    if (m < kDenseRunFrom) return -1;
    const int first = block_rows[0];
    for (int i = 0; i < m; ++i)
      if (block_rows[i] != first + i || rows[first + i].bound_var >= 0) return -1;
    return first;
  }
  static constexpr int kDenseRunFrom = 16;
};

}  // namespace hqp::detail
