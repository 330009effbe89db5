// The HCOD's updates (solver/src/hcod/decomposition.cpp) checked on their own, outside the
// search: random sequences of rows entering and leaving the blocks of a two-level layout (simple
// bounds, dense rows, rows that depend on others), each followed by decompositionError, which
// rebuilds every active row's coordinates from W L and checks Y's orthogonality and the blocks'
// columns. It also checks Block::w_identity: where it is set, W must be exactly the identity,
// since the products with W are then skipped.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <random>
#include <vector>

#include "hcod/decomposition.hpp"
#include "hcod/workspace.hpp"

namespace {

using hqp::Level;
using hqp::Problem;
using hqp::detail::Workspace;

constexpr double kRankThreshold = 1e-9;

/// Level 0: a simple bound on every variable; level 1: dense rows, the last two combinations of
/// the first ones (they add no rank once those are in); level 2: dense rows.
Problem updateProblem(int n, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> coef(0.5, 2.0);
  Problem p;
  p.n = n;
  Level bounds;
  bounds.A = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) bounds.A(j, j) = (j % 2 ? -1.0 : 1.0) * coef(rng);
  Level tasks;
  tasks.A = Eigen::MatrixXd::NullaryExpr(8, n, [&] { return normal(rng); });
  tasks.A.row(6) = 0.5 * tasks.A.row(0) - 2.0 * tasks.A.row(1);
  tasks.A.row(7) = tasks.A.row(2) + tasks.A.row(3) + tasks.A.row(4);
  Level hard;
  hard.A = Eigen::MatrixXd::NullaryExpr(5, n, [&] { return normal(rng); });
  for (Level* L : {&bounds, &tasks, &hard}) {
    L->lb = Eigen::VectorXd::Constant(L->A.rows(), -1.0);
    L->ub = Eigen::VectorXd::Constant(L->A.rows(), 1.0);
    p.levels.push_back(*L);
  }
  return p;
}

/// What the solver's prepareRows does for the decomposition: row norms, simple bounds
/// recognised, the other rows copied row-major.
void prepareRows(Workspace& ws, const Problem& p) {
  for (int k = 0; k < ws.levels; ++k) {
    const Level& L = p.levels[k];
    for (int i = 0; i < L.rows(); ++i) {
      const int g = ws.level_offset[k] + i;
      hqp::detail::RowInfo& r = ws.rows[g];
      r.level = k;
      r.row = i;
      r.norm = L.A.row(i).norm();
      int nonzeros = 0, last = -1;
      for (int j = 0; j < p.n; ++j)
        if (L.A(i, j) != 0.0) ++nonzeros, last = j;
      if (nonzeros == 1) {
        r.bound_var = last;
        r.bound_coef = L.A(i, last);
      } else {
        ws.A.row(g) = L.A.row(i);
      }
    }
  }
}

struct UpdateCounts {
  int appended = 0, hard = 0, removed = 0, removed_with_identity_w = 0, dependent_appended = 0;
};

/// Blocks 1 (level 0's own: bounds), 2 (level 1's pre: hard rows) and 3 (level 1's own, the
/// last): rows enter and leave as the search moves them (ActiveSearch::activate, deactivate).
UpdateCounts runRandomUpdates(std::uint32_t seed, int n, int steps) {
  std::mt19937 rng(seed);
  const Problem p = updateProblem(n, rng);
  Workspace ws;
  ws.resize(p);
  ws.problem = &p;
  prepareRows(ws, p);
  ws.resetBasis();
  const int last = 3;
  for (auto& B : ws.blocks) B.rows.clear();
  // Three bounds in level 0's block (decomposed by column swaps), four task rows in level 1's.
  for (int j : {1, 4, 7}) ws.blocks[1].rows.push_back(j);
  for (int i = 0; i < 4; ++i) ws.blocks[3].rows.push_back(ws.level_offset[1] + i);
  hqp::detail::rebuildBlocks(ws, 0, last, kRankThreshold);
  EXPECT_LT(hqp::detail::decompositionError(ws, last), 1e-12) << "seed " << seed << " after the first build";

  auto active = [&](int g) {
    for (int b = 0; b <= last; ++b)
      if (std::find(ws.blocks[b].rows.begin(), ws.blocks[b].rows.end(), g) != ws.blocks[b].rows.end()) return true;
    return false;
  };
  auto pick = [&](int first, int end) {
    std::vector<int> free;
    for (int g = first; g < end; ++g)
      if (!active(g)) free.push_back(g);
    if (free.empty()) return -1;
    return free[std::uniform_int_distribution<int>(0, static_cast<int>(free.size()) - 1)(rng)];
  };
  UpdateCounts counts;
  std::uniform_int_distribution<int> op(0, 9);
  for (int step = 0; step < steps; ++step) {
    const int kind = op(rng);
    const int free_columns = n - hqp::detail::blockEnd(ws, last);
    if (kind < 3) {  // a task row enters the last block (it may add no rank: an N row)
      const int g = pick(ws.level_offset[1], ws.level_offset[2]);
      if (g < 0) continue;
      const int r_before = ws.blocks[last].r;
      hqp::detail::appendRow(ws, last, g, kRankThreshold);
      counts.dependent_appended += ws.blocks[last].r == r_before;
      ++counts.appended;
    } else if (kind < 6) {  // a hard row (a bound or a level-2 row) enters the pre block
      if (free_columns == 0 && ws.blocks[last].r == 0) continue;
      const bool bound = kind < 5;
      const int g = bound ? pick(0, ws.level_offset[1]) : pick(ws.level_offset[2], ws.level_offset[3]);
      if (g < 0) continue;
      if (!hqp::detail::appendHardRow(ws, 2, last, g, kRankThreshold, /*require_rank=*/true)) continue;
      ++counts.hard;
    } else {  // a row of block 1, 2 or 3 leaves
      const int b = 1 + std::uniform_int_distribution<int>(0, 2)(rng);
      hqp::detail::Block& B = ws.blocks[b];
      if (B.m() == 0) continue;
      const int pos = std::uniform_int_distribution<int>(0, B.m() - 1)(rng);
      counts.removed_with_identity_w += B.w_identity && B.m() == B.r;
      const int rank_before = B.r;
      hqp::detail::removeRow(ws, b, pos, kRankThreshold);
      if (b < last && B.r == rank_before - 1) hqp::detail::passFreedColumn(ws, b, last, kRankThreshold);
      else if (b < last && B.r != rank_before) hqp::detail::rebuildBlocks(ws, b + 1, last, kRankThreshold);
      ++counts.removed;
    }
    const double err = hqp::detail::decompositionError(ws, last);
    EXPECT_LT(err, 1e-10) << "seed " << seed << ", step " << step << ", operation " << kind;
    if (err >= 1e-10) break;
  }
  return counts;
}

TEST(HcodUpdates, RandomEntriesAndExitsKeepTheDecompositionExact) {
  UpdateCounts total;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    const UpdateCounts c = runRandomUpdates(seed, 8 + static_cast<int>(seed % 7), 300);
    total.appended += c.appended;
    total.hard += c.hard;
    total.removed += c.removed;
    total.removed_with_identity_w += c.removed_with_identity_w;
    total.dependent_appended += c.dependent_appended;
  }
  // Both paths of a row's deletion, and dependent rows, were exercised.
  EXPECT_GT(total.removed_with_identity_w, 100);
  EXPECT_GT(total.removed - total.removed_with_identity_w, 100);
  EXPECT_GT(total.dependent_appended, 50);
  EXPECT_GT(total.hard, 500);
}

}  // namespace
