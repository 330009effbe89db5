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
  std::vector<RowInfo> rows;
  const Problem* problem = nullptr;
  /// Every row of the problem, stacked level after level, row-major (copied by
  /// each solve): the search reads rows, and a column-major A makes each row a
  /// strided access.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> A;

  /// Per level: c when the level is c I u = t (all variables, equalities), else 0;
  /// and t in variable order.
  std::vector<double> identity_coef;
  std::vector<Eigen::VectorXd> identity_target;
  std::vector<char> seen;  ///< scratch for the detection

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
  Eigen::VectorXd res, sres, lam_rows;
  /// Coordinates of a block's rows while it is built; row-major: the
  /// reduction works row by row (eq. 19).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> D;
  Eigen::MatrixXd damp;  ///< r x r buffer for the damped solve
  Eigen::MatrixXd hV, hT, hXV, hX;  ///< reflections of a block being factorised (compact WY)
  Eigen::VectorXd htau;
  std::vector<int> lrow_of, nrows, scratch_rows;

  /// Multipliers of each level's problem at the end of its search (as Result::lambda),
  /// used for the lexicographic release rule of lower levels.
  std::vector<Eigen::VectorXd> level_lambda;
  std::vector<char> level_lambda_valid;
  std::vector<double> scratch_values;

  // --- equality-only fast path (equality_fast_path.cpp) ---
  /// Stacked rows, reduced in place (total x n); row-major: every operation is on rows.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> eq_M;
  Eigen::VectorXd eq_b;   ///< stacked targets, rotated with the rows
  Eigen::MatrixXd eq_V;   ///< Householder vectors, one per coordinate (n x n)
  Eigen::VectorXd eq_tau;
  Eigen::MatrixXd eq_T, eq_W1;  ///< compact-WY scratch
  Eigen::VectorXd eq_y;
  std::vector<int> eq_lrow;  ///< per level, the rows holding L (level offset + p)
  int eq_rank = 0;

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

  // Row access, cheap for simple bounds.
  double rowDot(int g, const Eigen::VectorXd& x) const;
  /// out += alpha * a_g^T
  void addRowTo(int g, double alpha, Eigen::VectorXd& out) const;
  /// out = a_g^T Y[:, c0:]
  void rowCoordinates(int g, int c0, RowRef out) const;
};

}  // namespace hqp::detail
