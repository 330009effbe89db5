#include "active_search.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "column_dots.hpp"
#include "decomposition.hpp"
#include "ratio_test_bounds.hpp"
#include "small_triangular.hpp"
#include "stopwatch.hpp"

namespace hqp::detail {

ActiveSearch::ActiveSearch(Workspace& ws, const SolverOptions& options, bool use_memory)
    : ws_(ws), opt_(options), split_{options.time_breakdown}, use_memory_(use_memory) {
  const int total = ws.level_offset[ws.levels];
  max_iterations_ = options.max_iterations > 0 ? options.max_iterations : 10 * (total + ws.n) + 100;
  for (const RowInfo& r : ws.rows) has_inequalities_ = has_inequalities_ || !r.equality;
  min_norm_stage_ = has_inequalities_ && !(ws.levels > 0 && ws.identity_coef[ws.levels - 1] != 0.0);
}

double ActiveSearch::violation(int g, double au) const {
  const RowInfo& r = ws_.rows[g];
  return au < r.lb ? r.lb - au : (au > r.ub ? au - r.ub : 0.0);
}

std::int64_t ActiveSearch::rowId(int g) const {
  const RowInfo& r = ws_.rows[g];
  const Level& L = ws_.problem->levels[r.level];
  return L.row_ids.empty() ? r.row : L.row_ids[r.row];
}

int ActiveSearch::findRow(int level, std::int64_t id) const {
  const Level& L = ws_.problem->levels[level];
  if (L.row_ids.empty()) return (id >= 0 && id < L.rows()) ? ws_.level_offset[level] + static_cast<int>(id) : -1;
  for (int i = 0; i < L.rows(); ++i)
    if (L.row_ids[i] == id) return ws_.level_offset[level] + i;
  return -1;
}

Status ActiveSearch::run() {
  ws_.u.setZero();
  if (!use_memory_) ws_.resetBasis();  // else by the replay, when it needs Y
  for (Block& B : ws_.blocks) {
    B.rows.clear();
    B.r = 0;
    B.c0 = 0;
  }
  for (RowInfo& r : ws_.rows) r.block = -1;
  ws_.iterations = 0;
  ws_.degenerate_steps = 0;
  std::fill(ws_.level_lambda_valid.begin(), ws_.level_lambda_valid.end(), 0);
  const int stages = this->stages();
  // With the time warm start, the remembered active set is replayed first
  // (active_set_replay.cpp); the search solves the stages it could not certify.
  const int first = use_memory_ ? replayRemembered() : 0;
  if (use_memory_)
    warm_start_ = first < stages       ? WarmStart::Searched
                  : implicit_certified_ ? WarmStart::CertifiedImplicit
                                        : WarmStart::CertifiedExplicit;
  if (first == stages) return Status::Optimal;
  u_free_clear_ = !use_memory_;  // u = 0, unless the replay moved it
  std::vector<int>& per_stage = ws_.result.stage_iterations;  // zeroed by the solver
  auto stage = [&](int k) {
    const int before = ws_.iterations;
    const Status s = solveLevel(k, continue_replayed_ && k == first);
    per_stage[k] = ws_.iterations - before;
    return s;
  };
  for (int k = first; k < ws_.levels; ++k) {
    const Status s = stage(k);
    if (s != Status::Optimal) return s;
  }
  if (min_norm_stage_ && !(last_level_lambda_kept_ && minimumNormStageMovesNothing())) return stage(ws_.levels);
  return Status::Optimal;
}

void ActiveSearch::initialOwnRows(int k) {
  // Eq. (45): equalities, and every row violated at the current point, start
  // active; with the time warm start, so do the rows active last time.
  Block& own = ws_.blocks[ownBlock(k)];
  const double tol = opt_.feasibility_tolerance;
  for (int g = ws_.level_offset[k]; g < ws_.level_offset[k + 1]; ++g) {
    RowInfo& r = ws_.rows[g];
    if (r.equality) {
      r.side = 0;
    } else {
      const double au = ws_.rowDot(g, ws_.u);
      if (au < r.lb - tol * (1 + std::abs(r.lb))) r.side = -1;
      else if (au > r.ub + tol * (1 + std::abs(r.ub))) r.side = 1;
      else continue;
    }
    r.block = ownBlock(k);
    own.rows.push_back(g);
  }
  if (use_memory_) loadRemembered(ownBlock(k), k);  // capacity: the level's rows
}

bool ActiveSearch::tryHardGuess(int k, int pre, int last) {
  // Time warm start (Sec. XI): the rows of higher levels that level k held at
  // the previous control step are guessed active, and the LSE with them is
  // solved from the previous level's optimum. Rows that this point would
  // violate join the guess (one LSE each, like the blocking steps they
  // replace) until the point keeps every inactive row feasible: it is then a
  // valid start of the primal search, which releases wrong guesses by their
  // multipliers. A guess that cannot be completed is dropped.
  Block& P = ws_.blocks[pre];
  const int own = last == pre ? -1 : last;
  const int kmax = std::min(k, ws_.levels - 1);
  const auto t0 = split_.start();
  loadRemembered(pre, k - 1);  // stops at the block's preallocated size
  if (P.m() > 0) buildBlock(ws_, pre, pre == 0 ? 0 : blockEnd(ws_, pre - 1), opt_.rank_threshold, /*drop_dependent=*/true);
  if (P.m() == 0) {
    split_.add(ws_.t_warm, t0);
    return false;
  }
  if (own >= 0) buildBlock(ws_, own, blockEnd(ws_, pre), opt_.rank_threshold);
  bool accepted = false;
  for (int expansion = 0; expansion <= ws_.n; ++expansion) {
    if (ws_.iterations >= max_iterations_) break;
    ++ws_.iterations;
    computeTarget(pre, last);
    ws_.d = ws_.ustar - ws_.u;
    int blocking = -1;
    signed char side = 0;
    if (ratioTest(kmax, blocking, side) >= 1.0) {
      accepted = true;
      break;
    }
    RowInfo& r = ws_.rows[blocking];
    if (own >= 0 && r.level == k) {
      r.side = side;
      r.block = own;
      appendRow(ws_, own, blocking, opt_.rank_threshold);
      continue;
    }
    if (P.m() >= static_cast<int>(P.rows.capacity())) break;
    const bool ok = own >= 0 ? appendHardRow(ws_, pre, own, blocking, opt_.rank_threshold, true)
                             : appendRow(ws_, pre, blocking, opt_.rank_threshold, true);
    if (!ok) break;  // the guessed rows imply a violation of a dependent row: drop the guess
    r.side = side;
    r.block = pre;
  }
  if (accepted) {
    ws_.u = ws_.ustar;
    u_free_clear_ = true;
  } else {
    for (int g : P.rows) ws_.rows[g].block = -1;
    P.rows.clear();  // the caller rebuilds the blocks
  }
  split_.add(ws_.t_warm, t0);
  return accepted;
}

void ActiveSearch::prepareStage(int k, int pre, int last) {
  if (!opt_.level_warm_start && k > 0) {
    // "From scratch": forget the rows that earlier stages activated in higher
    // levels; this stage finds its own active set again.
    u_free_clear_ = false;  // fewer rows: more free columns
    for (int kk = 0; kk < k; ++kk) {
      for (int g : ws_.blocks[preBlock(kk)].rows) ws_.rows[g].block = -1;
      ws_.blocks[preBlock(kk)].rows.clear();
    }
    const auto t0 = split_.start();
    rebuildBlocks(ws_, 0, 2 * k - 1, opt_.rank_threshold);
    split_.add(ws_.t_decomposition, t0);
  }
  if (k < ws_.levels) initialOwnRows(k);
  // With a time warm start the guessed hard rows are placed first, so that
  // the own block is factorised once.
  if (!(use_memory_ && !ws_.memory[pre].empty() && tryHardGuess(k, pre, last))) {
    const auto t0 = split_.start();
    rebuildBlocks(ws_, pre, last, opt_.rank_threshold);
    split_.add(ws_.t_decomposition, t0);
  }
}

Status ActiveSearch::solveLevel(int k, bool continue_replayed) {
  current_level_ = k;
  const bool final_stage = (k == ws_.levels);
  const int pre = preBlock(k);
  const int own = final_stage ? -1 : ownBlock(k);
  const int last = final_stage ? pre : own;
  const int kmax = final_stage ? ws_.levels - 1 : k;

  // With continue_replayed, the replay left this stage's remembered active set
  // decomposed and its point feasible, only a multiplier sign failed: the
  // search goes on from there (its first iteration releases that row).
  if (continue_replayed) u_free_clear_ = false;
  else prepareStage(k, pre, last);

  const double dir_eps = 1e-13;
  // The own block's s = W_L^T (e - A u) of eq. 31 is carried from one
  // iteration to the next while the search only steps and activates hard
  // rows: the step moves u by Y_own L^{-1} s (plus a free part, which own's
  // rows do not see), so the residual's coordinates become (1 - tau) s, and a
  // hard row's activation rotates W's columns, which rotates s alike. This
  // saves the residuals of own's m rows and the m x r product with W per
  // such iteration (the dense last level of the scale cases: m = n). It is
  // recomputed after a full step, a release, or any refactorisation.
  bool own_t_ready = false;
  own_res_ready_ = false;
  for (;;) {
    if (ws_.iterations >= max_iterations_) return Status::MaxIterations;
    ++ws_.iterations;
    computeTarget(own >= 0 ? own : last + 1, last, own >= 0 ? &own_t_ready : nullptr);
    own_res_ready_ = false;
    ws_.d = ws_.ustar - ws_.u;
    int blocking = -1;
    signed char side = 0;
    const double tau = ratioTest(kmax, blocking, side);
    if (tau < 1.0) {
      ws_.u.noalias() += tau * ws_.d;
      if (tau * ws_.d.norm() <= dir_eps * (1 + ws_.u.norm())) {
        // Degenerate step: after a few in a row, Bland's smallest-index rule
        // (for both entering and leaving rows) rules out cycling.
        if (++ws_.degenerate_steps > 2 * ws_.n + 10) bland_ = true;
      } else {
        ws_.degenerate_steps = 0;
      }
      if (own_t_ready) ws_.own_t.head(ws_.blocks[own].r) *= 1.0 - tau;
      own_t_ready = activate(blocking, side, k, pre, own, own_t_ready);
      continue;
    }
    own_t_ready = false;
    ws_.u = ws_.ustar;
    u_free_clear_ = true;
    bool flip = false;
    const int g = wrongSignMultiplier(own, last - (own >= 0 ? 1 : 0), flip);
    if (g < 0) {
      if (!final_stage) ws_.level_lambda_valid[k] = 0;  // computed when a lower level needs it
      last_level_lambda_kept_ = k == ws_.levels - 1 && min_norm_stage_;
      return Status::Optimal;
    }
    if (flip) {
      ws_.rows[g].side = static_cast<signed char>(-ws_.rows[g].side);
      continue;
    }
    // Releasing a hard row moves neither u nor own's rows: the residuals that
    // the multiplier test computed serve the next target (a dense own block's
    // m x n product saved per release).
    own_res_ready_ = own >= 0 && ws_.rows[g].block != own;
    deactivate(g, own);
  }
}

void ActiveSearch::computeTarget(int from, int last, bool* own_t_ready) {
  // u* = u + sum_b Y_b L_b^{-1} W_b,L^T (e_b - A_b u)  for the blocks from..own
  // (eq. 31), then the free part of u is removed (minimum norm, Z^T u* = 0).
  ws_.ustar = ws_.u;
  for (int b = from; b <= last; ++b) {
    Block& B = ws_.blocks[b];
    if (B.r == 0) continue;
    if (B.identity) {
      if (own_t_ready && b == from) *own_t_ready = false;
      identityTarget(b);
      continue;
    }
    const int m = B.m(), r = B.r;
    const bool soft = (b % 2 == 1) && b < 2 * ws_.levels;
    auto s = ws_.sres.head(r);
    const bool carried = own_t_ready && b == from && !(soft && opt_.damping > 0);
    if (carried && *own_t_ready) {
      s = ws_.own_t.head(r);
    } else {
      auto res = ws_.res.head(m);
      if (own_t_ready && b == from && own_res_ready_) {
        res = ws_.own_res.head(m);
      } else {
        ws_.rowProducts(B.rows, m, ws_.ustar, res);
        for (int i = 0; i < m; ++i) res[i] = ws_.rows[B.rows[i]].target() - res[i];
      }
      if (B.w_identity) s = res.head(r);
      else columnDots(B.W.topLeftCorner(m, r), res, s);
      if (carried) ws_.own_t.head(r) = s;
      if (own_t_ready && b == from) *own_t_ready = carried;
    }
    if (soft && opt_.damping > 0) {
      // min ||L dy - s||^2 + mu^2 ||dy||^2  ->  (L^T L + mu^2 I) dy = L^T s
      // L with its (unmaintained) upper part zeroed, in a preallocated buffer:
      // a triangular-view product would allocate its dense copy.
      auto Ld = ws_.hT.topLeftCorner(r, r);
      Ld = B.L.topLeftCorner(r, r).triangularView<Eigen::Lower>();
      auto M = ws_.damp.topLeftCorner(r, r);
      M.noalias() = Ld.transpose() * Ld;
      M.diagonal().array() += opt_.damping * opt_.damping;
      auto rhs = ws_.yseg.head(r);
      rhs.noalias() = Ld.transpose() * s;
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(M);
      llt.solveInPlace(rhs);
      s = rhs;
    } else {
      solveLowerInPlace(B.L, r, s);
    }
    ws_.ustar.noalias() += ws_.Y.middleCols(B.c0, r) * s;
  }
  const int cz = blockEnd(ws_, last);
  const int nz = ws_.n - cz;
  if (nz > 0 && !u_free_clear_) {
    auto z = ws_.yseg.head(nz);
    columnDots(ws_.Y.rightCols(nz), ws_.ustar, z);
    ws_.ustar.noalias() -= ws_.Y.rightCols(nz) * z;
  }
}

double ActiveSearch::ratioTest(int kmax, int& blocking, signed char& side) {
  const double dn = ws_.d.norm();
  blocking = -1;
  double best = 1.0;
  // A step at the rounding level of u (e.g. after releasing one of several
  // copies of an active row) moves nothing: letting it block makes copies
  // enter and leave in turn forever.
  if (dn <= 1e-14 * (1.0 + ws_.u.norm())) return 1.0;
  for (int level = 0; level <= kmax; ++level) {
    if (ws_.level_inequalities[level] == 0) continue;  // equality rows never block
    const int end = ws_.level_offset[level + 1];
    if (kHaveBoundRatioTest && ws_.level_ratio_kernel[level] != Workspace::kRatioRowLoop && !bland_) {
      if (ws_.level_ratio_kernel[level] == Workspace::kRatioBounds)
        boundLevelRatioTest(ws_, ws_.level_offset[level], end, ws_.d.data(), ws_.u.data(), dn, &best, &blocking, &side);
      else
        denseLevelRatioTest(ws_, ws_.level_offset[level], end, ws_.d.data(), ws_.u.data(), dn, &best, &blocking, &side);
      continue;
    }
    for (int g = ws_.level_offset[level]; g < end; ++g) {
      const RowInfo& r = ws_.rows[g];
      if (r.block >= 0 || r.equality) continue;
      const double ad = ws_.rowDot(g, ws_.d);
      if (std::abs(ad) <= 1e-12 * r.norm * dn) continue;
      // Moving towards an infinite side (a one-sided row leaving its bound): no
      // product with u needed.
      const double bound = ad > 0 ? r.ub : r.lb;
      if (std::abs(bound) == kInf) continue;
      constexpr double tie = 1e-14;
      const double slack = bound - ws_.rowDot(g, ws_.u);
      // Rows that cannot block (step to the bound beyond the best one, with a
      // margin over the rounding of the division) skip the division.
      if ((ad > 0 ? slack : -slack) > (best + tie) * std::abs(ad) * (1.0 + 1e-12)) continue;
      const double t = std::max(slack / ad, 0.0);
      if (t >= 1.0) continue;
      const signed char s = ad > 0 ? 1 : -1;
      const bool better = blocking < 0 || t < best - tie || (bland_ ? (t <= best + tie && g < blocking) : t < best);
      if (better) {
        best = t;
        blocking = g;
        side = s;
      }
    }
  }
  return blocking >= 0 ? best : 1.0;
}

void ActiveSearch::identityTarget(int b) {
  // min ||c u - t||^2 over the free columns Z: y_Z = Z^T t / c (with damping
  // mu: y_Z = (c Z^T t + mu^2 Z^T u) / (c^2 + mu^2)).
  const Block& B = ws_.blocks[b];
  const int level = b / 2;
  const double c = ws_.identity_coef[level];
  const double mu2 = opt_.damping * opt_.damping;
  auto Z = ws_.Y.rightCols(B.r);
  auto yt = ws_.yseg.head(B.r);
  auto yc = ws_.sres.head(B.r);
  columnDots(Z, ws_.identity_target[level], yt);
  columnDots(Z, ws_.ustar, yc);
  yt = (c * yt + mu2 * yc) / (c * c + mu2) - yc;
  ws_.ustar.noalias() += Z * yt;
}

template <typename Visit>
void ActiveSearch::backSubstitute(int last, Visit&& visit) {
  // Eq. (39) solved hierarchically on the HCOD: the L rows of block b are the
  // only rows of blocks <= b acting on its columns, so lambda_b = W_b,L L_b^{-T}
  // Y_b^T g; then g -= A_b^T lambda_b and the next block up. N rows get 0.
  for (int b = last; b >= 0; --b) {
    Block& B = ws_.blocks[b];
    const int m = B.m(), r = B.r;
    if (m == 0) continue;
    auto lam = ws_.lam_rows.head(m);
    if (B.identity) {
      // W = Y, L = c I: the L rows take Z Z^T g, shared out on the variables.
      const double c = ws_.identity_coef[b / 2];
      auto Z = ws_.Y.rightCols(r);
      auto mu = ws_.yseg.head(r);
      columnDots(Z, ws_.g, mu);
      ws_.scratch_n.noalias() = Z * mu;
      ws_.g -= ws_.scratch_n;
      for (int i = 0; i < m; ++i) lam[i] = ws_.scratch_n[ws_.rows[B.rows[i]].bound_var] / c;
    } else if (r > 0) {
      auto mu = ws_.yseg.head(r);
      columnDots(ws_.Y.middleCols(B.c0, r), ws_.g, mu);
      solveLowerTransposedInPlace(B.L, r, mu);
      if (B.w_identity) {
        lam.head(r) = mu;
        lam.tail(m - r).setZero();
      } else {
        lam.noalias() = B.W.topLeftCorner(m, r) * mu;
      }
      ws_.subtractRows(B.rows, m, lam, ws_.g);
    } else {
      lam.setZero();
    }
    for (int i = 0; i < m; ++i) visit(B.rows[i], lam[i]);
  }
}

int ActiveSearch::wrongSignMultiplier(int own, int last_hard_block, bool& flip, double need_share) {
  int best = -1;
  double best_val = 0.0;
  flip = false;
  auto consider = [&](int g, double val, bool is_flip) {
    const bool better = bland_ ? (best < 0 || g < best) : val > best_val;
    if (better) {
      best = g;
      best_val = val;
      flip = is_flip;
    }
  };
  ws_.g.setZero();
  // In the last level's stage these are that level's multipliers at this point (as
  // levelMultipliers computes them), written for every row of the blocks: kept for
  // minimumNormStageMovesNothing, which reads only those rows (inactive rows' entries may be
  // stale; level_lambda_valid stays 0, so the lexicographic rule computes the level afresh).
  Eigen::VectorXd* kept =
      own >= 0 && min_norm_stage_ && current_level_ == ws_.levels - 1 ? &ws_.level_lambda[current_level_] : nullptr;
  // A level met exactly has no multiplier, so no row with the wrong sign (not where the last
  // level's multipliers are kept: they are written below).
  if (own >= 0 && !kept && metExactly(ws_.blocks[own])) return -1;
  if (own >= 0) {
    // Own rows: the multiplier is the slack itself (eq. 38), lambda = w.
    const Block& B = ws_.blocks[own];
    const int m = B.m();
    auto au_rows = ws_.res.head(m);  // free here (computeTarget's scratch)
    ws_.rowProducts(B.rows, m, ws_.u, au_rows);
    auto w_rows = ws_.lam_rows.head(m);  // backSubstitute below starts at the block before own
    for (int i = 0; i < m; ++i) {
      const int g = B.rows[i];
      const RowInfo& r = ws_.rows[g];
      const double au = au_rows[i];
      const double w = au - r.target();
      w_rows[i] = w;
      ws_.own_res[i] = -w;
      if (kept) (*kept)[g] = w;
      if (wrongSign(g, w)) {
        const bool beyond_other = r.side > 0 ? au < r.lb : au > r.ub;
        consider(g, std::abs(w) / std::max(r.norm, 1e-300), beyond_other);
      }
    }
    ws_.subtractRows(B.rows, m, w_rows, ws_.g);
  } else {
    ws_.g = -ws_.u;  // minimum-norm stage: objective 1/2 ||u||^2
  }
  ws_.scratch_rows.clear();
  ws_.scratch_values.clear();
  backSubstitute(last_hard_block, [&](int g, double lam) {
    if (kept) (*kept)[g] = lam;
    if (!wrongSign(g, lam)) return;
    // Rows violated at their own level's optimum keep their frozen slack
    // (eq. 36). Tested after the sign: most rows have the right one, and this
    // needs a^T u.
    if (!heldAtBound(g, ws_.rowDot(g, ws_.u))) return;
    const RowInfo& r = ws_.rows[g];
    ws_.scratch_rows.push_back(g);
    ws_.scratch_values.push_back(std::abs(lam) / std::max(r.norm, 1e-300));
  });
  // Lexicographic rule (IJRR 2014): a hard row may be released only if no
  // level between its own and this one needs it (their multipliers on it are
  // zero); otherwise releasing it could not move the point. Those levels'
  // multipliers are computed here, once per level, when first needed.
  for (std::size_t c = 0; c < ws_.scratch_rows.size(); ++c) {
    const int g = ws_.scratch_rows[c];
    const RowInfo& r = ws_.rows[g];
    bool needed = false;
    for (int i = r.level + 1; i < current_level_ && !needed; ++i) {
      if (!ws_.level_lambda_valid[i]) {
        levelMultipliers(i, ws_.level_lambda[i]);
        ws_.level_lambda_valid[i] = 1;
      }
      needed = levelNeedsRow(i, g, need_share);
    }
    if (!needed) consider(g, ws_.scratch_values[c], false);
  }
  return best;
}

bool ActiveSearch::minimumNormStageMovesNothing() const {
  const int last = ws_.levels - 1, own = ownBlock(last);
  if (blockEnd(ws_, own) != ws_.n) return false;  // free columns: the stage chooses among them
  for (int b = 0; b <= own; ++b) {
    for (int g : ws_.blocks[b].rows) {
      const RowInfo& r = ws_.rows[g];
      if (r.equality || !heldAtBound(g, ws_.rowDot(g, ws_.u))) continue;  // never released
      if (r.level == last || !levelNeedsRow(last, g, 1.0)) return false;  // the stage could release it
    }
  }
  return true;
}

bool ActiveSearch::levelNeedsRow(int lv, int g, double share) const {
  return std::abs(ws_.level_lambda[lv][g]) > share * opt_.multiplier_tolerance * std::max(1.0, ws_.rows[g].norm);
}

bool ActiveSearch::activate(int g, signed char side, int k, int pre, int own, bool own_t_ready) {
  RowInfo& r = ws_.rows[g];
  r.side = side;
  const auto t0 = split_.start();
  bool own_t_kept = false;
  if (own >= 0 && r.level == k) {
    r.block = own;
    appendRow(ws_, own, g, opt_.rank_threshold);
  } else {
    Block& P = ws_.blocks[pre];
    r.block = pre;
    if (P.m() < static_cast<int>(P.rows.capacity())) {
      if (own >= 0) {
        own_t_kept = own_t_ready;
        appendHardRow(ws_, pre, own, g, opt_.rank_threshold, false, own_t_kept ? &own_t_kept : nullptr);
      } else {
        appendRow(ws_, pre, g, opt_.rank_threshold);
      }
    } else {
      P.rows.push_back(g);  // beyond the preallocated size: correct, may allocate
      rebuildBlocks(ws_, pre, own >= 0 ? own : pre, opt_.rank_threshold);
    }
  }
  split_.add(ws_.t_decomposition, t0);
  return own_t_kept;
}

void ActiveSearch::deactivate(int g, int own) {
  RowInfo& r = ws_.rows[g];
  const int b = r.block;
  Block& B = ws_.blocks[b];
  const int pos = static_cast<int>(std::find(B.rows.begin(), B.rows.end(), g) - B.rows.begin());
  r.block = -1;
  u_free_clear_ = false;
  const auto t0 = split_.start();
  const int rank_before = B.r;
  removeRow(ws_, b, pos, opt_.rank_threshold);
  const int last = own >= 0 ? own : static_cast<int>(ws_.blocks.size()) - 1;
  // A dependent row left: the block's columns still span the same space and
  // the later blocks are intact. A rank lost frees one column for them.
  if (b < last && B.r != rank_before) {
    if (B.r == rank_before - 1) passFreedColumn(ws_, b, last, opt_.rank_threshold);
    else rebuildBlocks(ws_, b + 1, last, opt_.rank_threshold);
  }
  split_.add(ws_.t_decomposition, t0);
}

void ActiveSearch::levelMultipliers(int k, Eigen::Ref<Eigen::VectorXd> lambda) {
  if (implicit_certified_) {  // computed by the certificate (same point, same active set)
    lambda = ws_.level_lambda[k].head(lambda.size());
    return;
  }
  lambda.setZero();
  const Block& B = ws_.blocks[ownBlock(k)];
  // Later stages move only along columns a level's rows do not see, so a level met exactly at
  // its stage stays so: the lexicographic rule asks for such levels (CoM, feet) at every
  // multiplier test of the stages below them, and they have no multiplier.
  if (metExactly(B)) return;
  ws_.g.setZero();
  const int m = B.m();
  auto w = ws_.res.head(m);  // scratch: the callers are done with computeTarget's residuals
  ws_.rowProducts(B.rows, m, ws_.u, w);
  for (int i = 0; i < m; ++i) {
    w[i] -= ws_.rows[B.rows[i]].target();
    lambda[B.rows[i]] = w[i];
  }
  ws_.subtractRows(B.rows, m, w, ws_.g);
  backSubstitute(preBlock(k), [&](int g, double lam) { lambda[g] = lam; });
}

}  // namespace hqp::detail
