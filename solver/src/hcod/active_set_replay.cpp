// Time warm start, first try (paper Sec. XI; IJRR 2014 Sec. 5): along a smooth
// trajectory the optimal active set rarely changes from one control step to
// the next. The remembered active set of every stage is decomposed at once and
// its solution certified with the tests that end a stage of the search (signs
// of the multipliers, eq. 38-39, stage by stage; feasibility of every row
// outside the own blocks at the final point). When it passes, the solve costs
// one HCOD and one back-substitution per stage. Otherwise the longest prefix
// of certified stages whose point keeps their rows is kept (decomposition and
// point) and the search resumes after it, the remembered rows as its guess.
#include <algorithm>
#include <cmath>

#include "active_search.hpp"
#include "decomposition.hpp"
#include "stopwatch.hpp"

namespace hqp::detail {

bool ActiveSearch::loadRemembered(int b, int max_level) {
  Block& B = ws_.blocks[b];
  for (const RememberedRow& m : ws_.memory[b]) {
    if (m.level > max_level) continue;
    const int g = findRow(m.level, m.id);
    if (g < 0) continue;  // the row left the problem: the replay is still a valid guess
    RowInfo& r = ws_.rows[g];
    if (r.block >= 0 || r.equality) continue;
    if ((m.side < 0 && r.lb == -kInf) || (m.side > 0 && r.ub == kInf)) continue;
    if (B.m() >= static_cast<int>(B.rows.capacity())) return false;  // would allocate
    r.side = m.side;
    r.block = b;
    B.rows.push_back(g);
  }
  return true;
}

double ActiveSearch::heldRowViolation(int g) const {
  // Own rows (block 2k+1) may keep a slack; rows outside the active set and
  // hard rows of pre blocks (2k) must hold: a dependent hard row is not
  // enforced by the decomposition, only by the point that activated it.
  const RowInfo& r = ws_.rows[g];
  if (r.block >= 0 && r.block % 2 == 1 && r.block < 2 * ws_.levels) return 0.0;
  const double au = ws_.rowDot(g, ws_.u);
  return au < r.lb ? (r.lb - au) / (1 + std::abs(r.lb)) : (au > r.ub ? (au - r.ub) / (1 + std::abs(r.ub)) : 0.0);
}

int ActiveSearch::firstInfeasibleLevel(int levels) const {
  for (int g = 0; g < ws_.level_offset[levels]; ++g)
    if (heldRowViolation(g) > opt_.feasibility_tolerance) return ws_.rows[g].level;
  return levels;
}

void ActiveSearch::clearBlocksFrom(int first) {
  for (int b = first; b < static_cast<int>(ws_.blocks.size()); ++b) {
    Block& B = ws_.blocks[b];
    for (int g : B.rows) ws_.rows[g].block = -1;
    B.rows.clear();
    B.r = 0;
    B.c0 = 0;
  }
}

int ActiveSearch::replayRemembered() {
  const auto t0 = split_.start();
  const int p = ws_.levels;
  const int stages = this->stages();
  // Own blocks: the level's equalities (always active) and its remembered
  // inequality rows; pre blocks: the remembered hard rows of higher levels.
  bool loaded = true;
  for (int k = 0; k < p && loaded; ++k) {
    loaded = loaded && loadRemembered(preBlock(k), k - 1);
    Block& own = ws_.blocks[ownBlock(k)];
    for (int g = ws_.level_offset[k]; g < ws_.level_offset[k + 1]; ++g) {
      RowInfo& r = ws_.rows[g];
      if (!r.equality) continue;
      r.side = 0;
      r.block = ownBlock(k);
      own.rows.push_back(g);
    }
    loaded = loaded && loadRemembered(ownBlock(k), k);
  }
  loaded = loaded && loadRemembered(preBlock(p), p - 1);
  split_.add(ws_.t_decomposition, t0);
  // Most steps are certified without forming Y (implicit_replay.cpp).
  if (loaded && opt_.damping == 0.0 && replayImplicitBasis()) return stages;
  const auto t_explicit = split_.start();
  ws_.resetBasis();
  if (loaded) rebuildBlocks(ws_, 0, preBlock(p), opt_.rank_threshold);
  split_.add(ws_.t_decomposition, t_explicit);

  const auto t1 = split_.start();
  if (!loaded) {
    clearBlocksFrom(0);
    split_.add(ws_.t_warm, t1);
    return 0;
  }
  // The stages are replayed in order (eq. 31, block by block). Stage k is
  // certified when its multipliers have the right signs (eq. 38-39, the test
  // that ends a stage of the search); the whole set is optimal when, besides,
  // the final point keeps every row outside the own blocks (inactive rows, and
  // hard rows of pre blocks: a dependent hard row is held by the point that
  // activated it, not by the decomposition).
  int certified = 0;
  for (; certified < stages; ++certified) {
    const int k = certified;
    current_level_ = k;
    const bool final_stage = (k == p);
    const int own = final_stage ? -1 : ownBlock(k);
    const int last = final_stage ? preBlock(p) : own;
    computeTarget(preBlock(k), last);
    ws_.u = ws_.ustar;
    bool flip = false;
    if (wrongSignMultiplier(own, final_stage ? last : own - 1, flip, kCertifyNeedShare) >= 0) break;  // a certificate
    if (!final_stage) ws_.level_lambda_valid[k] = 0;
  }
  ++ws_.iterations;
  if (certified == stages && firstInfeasibleLevel(p) == p) {
    split_.add(ws_.t_warm, t1);
    return stages;
  }
  // Stage k's multipliers failed, stages before it passed: when its point
  // u_k keeps every row outside the own blocks of levels <= k (the search's
  // invariant: hard rows exact, inactive rows feasible), u_k is where the
  // primal search of stage k would stand with this active set, and it goes
  // on from there with the blocks as they are; the later stages start afresh.
  if (certified < stages) {
    const int k = certified;
    const int levels_checked = k == p ? p : k + 1;
    if (firstInfeasibleLevel(levels_checked) == levels_checked) {
      clearBlocksFrom(k == p ? preBlock(p) + 1 : ownBlock(k) + 1);
      for (int kk = k; kk < p; ++kk) ws_.level_lambda_valid[kk] = 0;
      continue_replayed_ = true;
      split_.add(ws_.t_warm, t1);
      return k;
    }
  }
  // Otherwise the longest prefix of certified stages whose point u_k keeps the
  // rows of levels <= k is kept: u_k is then optimal for levels 0..k at once,
  // a valid start for the search of stage k + 1. (A level's point is not
  // unique: an infeasible u_k does not condemn the stages below it.)
  int resume = 0;
  ws_.u.setZero();
  ws_.d.setZero();  // u of the kept prefix
  for (int k = 0; k < std::min(certified, p); ++k) {
    computeTarget(preBlock(k), ownBlock(k));
    ws_.u = ws_.ustar;
    if (firstInfeasibleLevel(k + 1) == k + 1) {
      resume = k + 1;
      ws_.d = ws_.u;
    }
  }
  ws_.u = ws_.d;
  clearBlocksFrom(preBlock(resume));
  for (int k = resume; k < p; ++k) ws_.level_lambda_valid[k] = 0;
  split_.add(ws_.t_warm, t1);
  return resume;
}

}  // namespace hqp::detail
