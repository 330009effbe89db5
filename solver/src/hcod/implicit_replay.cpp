// Time warm start with an implicit basis (paper Sec. XI; the HCOD of Sec. V
// with Y kept as its reflections, as the equality fast path of Sec. VI does).
//
// Along a trajectory most steps keep the previous active set, and then every
// block of the HCOD is usually full rank except the scaled-identity last
// level (posture, velocity minimisation): all active rows together have the
// factorisation A_act = [X 0] Y^T, X lower triangular, one reflection (or,
// for a bound met before any reflection, one column swap) per row. Forming Y
// explicitly, as the search needs it, costs O(n^2) per row; applying its
// reflections to one row costs O(n) per reflection. So the remembered set is
// first factorised this way, the stages solved by one forward substitution
// (eq. 31 for every block at once) and certified by the tests that end a
// stage of the search (eq. 38-39, and the lexicographic rule of IJRR 2014),
// each stage's multipliers by one back substitution (eq. 39). A set with a
// conflict is factorised in priority order instead
// (implicit_replay_hierarchical.cpp). A failed test leads to a few guesses
// (a wrong-sign row leaves, or a violated row joins), each certified again;
// after that, damping, or a hard row that adds no rank, the explicit replay
// (active_set_replay.cpp) takes over from the remembered set.
#include <algorithm>
#include <cmath>

#include "active_search.hpp"
#include "implicit_basis.hpp"
#include "stopwatch.hpp"

namespace hqp::detail {

using namespace implicit_basis;

bool ActiveSearch::replayImplicitBasis() {
  const int n = ws_.n, p = ws_.levels;
  const int num_blocks = 2 * p + 1;
  // A scaled-identity level owns every column left (y_Z = Z^T t / c): rows
  // of later blocks would add no rank.
  int identity_block = -1;
  for (int b = 0; b < num_blocks; ++b) {
    const Block& B = ws_.blocks[b];
    if (identity_block >= 0 && B.m() > 0) return false;
    if ((b % 2 == 1) && b < 2 * p && ws_.identity_coef[b / 2] != 0.0 && B.m() == n) identity_block = b;
  }
  // Rows the point violates join the set, rows with a wrong-sign multiplier
  // leave it, and the set is factorised and certified again: a guess, each
  // one verified by the whole certificate (the search's own steps are left
  // to the explicit path). Rows of the identity level or below are not guessed.
  const int guess_levels = identity_block >= 0 ? identity_block / 2 : p;
  // Guesses are made on the working set itself and undone, last first, when
  // the replay gives up, so that the explicit path starts from the
  // remembered set with its rows in their order (a block's order decides
  // which of its dependent rows become N rows). A row is added at most once
  // (no cycling; the guesses are few anyway).
  struct Guess {
    int row;
    int block;          // the block it was released from, or added to
    bool added;
    int stage;          // released: the stage whose test failed
    int pos;            // released: its position in the block
    signed char side;   // its side before the guess
  };
  Guess guess[kImplicitGuesses];
  int guesses = 0;
  auto undo = [&]() {
    for (int i = guesses - 1; i >= 0; --i) {
      const Guess& q = guess[i];
      RowInfo& r = ws_.rows[q.row];
      auto& rows = ws_.blocks[q.block].rows;
      if (q.added) {
        rows.erase(std::find(rows.begin(), rows.end(), q.row));
        r.block = -1;
      } else {
        rows.insert(rows.begin() + q.pos, q.row);  // within capacity: it was there
        r.block = q.block;
      }
      r.side = q.side;
    }
  };
  // Adds row g to block gb on the side the point violates.
  auto addRow = [&](int g, int gb) {
    RowInfo& r = ws_.rows[g];
    guess[guesses++] = {g, gb, true, -1, -1, r.side};
    r.side = ws_.rowDot(g, ws_.u) < r.lb ? -1 : 1;
    r.block = gb;
    ws_.blocks[gb].rows.push_back(g);
  };
  // Releases row g, whose multiplier failed the test of stage `stage`.
  auto releaseRow = [&](int g, int stage) {
    RowInfo& r = ws_.rows[g];
    auto& rows = ws_.blocks[r.block].rows;
    const auto at = std::find(rows.begin(), rows.end(), g);
    guess[guesses++] = {g, r.block, false, stage, static_cast<int>(at - rows.begin()), r.side};
    rows.erase(at);
    r.block = -1;
  };
  // Whether the set is known to hold a conflict: a guess that adds a row
  // keeps every row that added no rank before adding none (the span in front
  // of it only grows), so factorImplicit would fail again; a release may end
  // the conflict.
  bool conflict_known = false;
  for (;;) {
    const auto t0 = split_.start();
    // A set with a conflict (a row that adds no rank) is factorised again in
    // priority order, its N rows kept (implicit_replay_hierarchical.cpp).
    bool target_done = false;
    int slots = conflict_known ? -1 : factorImplicit(identity_block, target_done);
    const bool hierarchical = slots < 0;
    conflict_known = hierarchical;
    if (hierarchical) slots = factorHierarchical(identity_block);
    if (slots >= 0 && hierarchical) solveHierarchical(identity_block);
    else if (slots >= 0) solveImplicit(slots, identity_block, target_done);
    split_.add(ws_.t_decomposition, t0);
    if (slots < 0) break;  // a hard row that adds no rank: left to the explicit HCOD
    const auto t1 = split_.start();
    ++ws_.iterations;
    int release = -1;
    const bool signs = hierarchical ? certifyHierarchical(identity_block, release)
                                    : certifyImplicit(slots, identity_block, release);
    // Rows released by a guess were at their bound at the previous optimum:
    // "crossed at once" would always name them first, and the row the search
    // would meet first is more often another one (humanoid step 41).
    int released_rows[kImplicitGuesses], num_released = 0;
    for (int i = 0; i < guesses; ++i)
      if (!guess[i].added) released_rows[num_released++] = guess[i].row;
    int violated = 0;
    const int add = firstCrossedRow(p, violated, released_rows, num_released);
    split_.add(ws_.t_warm, t1);
    if (signs && add < 0) {
      implicit_certified_ = true;
      return true;
    }
    // Violated rows of distinct joints each need a guess of their own (and a
    // wrong sign one more): when the remembered set's point violates more
    // rows than there are guesses, the set has changed too much for this
    // replay, and its factorisations would be spent for nothing. After a
    // guess that count says less: rows that the point only overshot because
    // the first crossed row was not held yet drop out once it is (one guess
    // can clear several), so then it stops the replay only on a sign failure.
    const int needed = guesses == 0 || !signs ? violated + (signs ? 0 : 1) : 1;
    if (guesses + needed > kImplicitGuesses) break;
    // Which guesses touched the crossed row already.
    int released_by = -1;
    bool added = false;
    for (int i = 0; add >= 0 && i < guesses; ++i) {
      if (guess[i].row != add) continue;
      if (guess[i].added) added = true;
      else released_by = i;
    }
    // A wrong sign is acted on first (the multipliers name the row to drop,
    // the crossed rows follow from the set), except when the point crosses a
    // row that a guess released: that release overshot, and the multipliers
    // of a point beyond it say little (humanoid step 44: released in the hand
    // stage, the row is needed again by the velocity stage; releasing more
    // rows first spends the guesses for nothing). Always adding the crossed
    // row first: 9.78 instead of 9.05 iterations per step on the first 800
    // steps of the paper's self-collision stack (measured).
    if (!signs && released_by < 0) {
      if (release < 0) break;  // an own row on the wrong side of its bound
      releaseRow(release, current_level_);  // current_level_: the stage whose test failed
      conflict_known = false;
      continue;
    }
    const RowInfo& r = ws_.rows[add];
    if (r.block >= 0 || r.level >= guess_levels || added) break;
    // A hard row from the stage after its own level on: where the search
    // would have met it at the latest (placed later, a fallback search of
    // the next control step needs more iterations: measured). A row that a
    // guess released because stage s needed it no more, and that the point
    // then crosses, is held again from stage s + 1 on: stage s's optimum
    // leaves it, a later stage's pushes back through it (the search, too,
    // releases it in stage s and meets it again in a later one).
    const int gb = released_by >= 0 ? preBlock(guess[released_by].stage + 1) : preBlock(r.level + 1);
    if (gb > 2 * p || (identity_block >= 0 && gb > identity_block)) break;  // no such stage before the identity level
    if (ws_.blocks[gb].m() >= static_cast<int>(ws_.blocks[gb].rows.capacity())) break;
    addRow(add, gb);
  }
  undo();
  ws_.u.setZero();  // the explicit replay starts from 0
  return false;
}

int ActiveSearch::firstCrossedRow(int levels, int& violated, const int* released, int num_released) const {
  // The primal search's ratio test on the segment from the previous optimum
  // (feasible for the previous problem, close to feasible for this one) to
  // the replayed point: the row met first is the one a search from there
  // would activate first. The most violated row at the replayed point can be
  // one that the point overshoots only because that row is not held yet:
  // guessed first, it costs a guess and a release (2026-12-21: humanoid
  // step 40, most violated 21, 20, 19; first crossed 20, 21, 7, the optimal
  // set).
  int first = -1;
  double first_s = 4.0, first_v = 0.0;
  violated = 0;
  for (int g = 0; g < ws_.level_offset[levels]; ++g) {
    const double v = heldRowViolation(g);
    if (v <= opt_.feasibility_tolerance) continue;
    ++violated;
    const RowInfo& r = ws_.rows[g];
    const double au = ws_.rowDot(g, ws_.u), a0 = ws_.rowDot(g, ws_.u_previous);
    const bool below = au < r.lb;
    const double bound = below ? r.lb : r.ub;
    // Violated at the previous optimum too (the bound moved): crossed at 0.
    double s = (below ? a0 <= bound : a0 >= bound) ? 0.0 : (bound - a0) / (au - a0);
    if (std::find(released, released + num_released, g) != released + num_released) s += 2.0;  // after the others
    if (s < first_s - 1e-12 || (s <= first_s + 1e-12 && v > first_v)) {
      first = g;
      first_s = s;
      first_v = v;
    }
  }
  return first;
}

int ActiveSearch::factorImplicit(int identity_block, bool& target_done) {
  const int n = ws_.n, p = ws_.levels;
  const int num_blocks = 2 * p + 1;
  auto& X = ws_.ib_X;
  // When every active row is exact (no row adds a conflict, which is what
  // this replay accepts), the final point is the one that holds all of them
  // and is closest to the identity level's target (or of minimum norm), and
  // the only stages with non-zero multipliers are those whose objective sees
  // all the active rows as hard: the identity level and the minimum-norm
  // stage. Both are independent of the rows' order, so bounds come first,
  // each by a column swap (Y stays a permutation), and the dense rows after,
  // in priority order, one reflection each.
  for (int j = 0; j < n; ++j) ws_.ib_var_of_col[j] = ws_.ib_col_of_var[j] = j;
  int slots = 0;
  for (int b = 0; b < num_blocks; ++b) {
    if (b == identity_block) continue;
    for (const int g : ws_.blocks[b].rows) {
      const RowInfo& r = ws_.rows[g];
      if (r.bound_var < 0) continue;
      const int c = ws_.ib_col_of_var[r.bound_var];
      // A variable bounded twice: the second row adds no rank.
      if (c < slots || !addsRank(std::abs(r.bound_coef), r.norm, opt_.rank_threshold)) return -1;
      moveVariableColumn(ws_, r.bound_var, slots);
      X.row(slots).head(slots).setZero();
      X(slots, slots) = r.bound_coef;
      ws_.ib_tau[slots] = 0.0;
      ws_.ib_slot_row[slots] = g;
      ws_.ib_slot_block[slots] = b;
      ++slots;
    }
  }
  // Dense rows in packets of kLanes rows, held by columns in ib_P (entry
  // (j, lane) at j * kLanes + lane): a reflection is applied to a whole packet
  // with one vector operation per coordinate.
  int dense = 0;
  for (int b = 0; b < num_blocks; ++b) {
    if (b == identity_block) continue;
    for (const int g : ws_.blocks[b].rows) {
      if (ws_.rows[g].bound_var >= 0) continue;
      if (slots + dense == n) return -1;  // more rows than variables: one adds no rank
      ws_.ib_slot_row[slots + dense] = g;
      ws_.ib_slot_block[slots + dense] = b;
      ++dense;
    }
  }
  // The identity level's target t rides in a spare lane of the last packet:
  // it receives every reflection, and Y^T t costs no pass of its own.
  const double* t_var = identity_block >= 0 ? ws_.identity_target[identity_block / 2].data() : nullptr;
  bool t_done = false;
  double* P = ws_.ib_P.data();
  for (int first = slots; first < slots + dense; first += kLanes) {
    const int lanes = std::min(kLanes, slots + dense - first);
    const bool carry_t = t_var && lanes < kLanes;
    // Coordinate by coordinate: each packet is written whole (one cache line,
    // no zero fill first: unused lanes get 0 here), the lanes' entries read
    // from their rows (and the target's lane) (2 % of a time-warm step).
    const double* rows[kLanes];
    for (int q = 0; q < kLanes; ++q)
      rows[q] = q < lanes ? ws_.A.row(ws_.ib_slot_row[first + q]).data() : (q == lanes && carry_t ? t_var : nullptr);
    const int filled = carry_t ? lanes + 1 : lanes;
    for (int c = 0; c < n; ++c) {
      const int var = ws_.ib_var_of_col[c];
      double* pc = P + c * kLanes;
      for (int q = 0; q < filled; ++q) pc[q] = rows[q][var];
      for (int q = filled; q < kLanes; ++q) pc[q] = 0.0;
    }
    for (int piv = 0; piv < first; ++piv) reflectPacket(ws_, piv, P);
    for (int q = 0; q < lanes; ++q) {
      const int s_new = first + q;
      const int len = n - s_new;
      auto rest = ws_.ib_w.head(len);
      for (int j = 0; j < len; ++j) rest[j] = P[(s_new + j) * kLanes + q];
      if (!addsRank(rest.norm(), ws_.rows[ws_.ib_slot_row[s_new]].norm, opt_.rank_threshold)) return -1;
      reflectLaneToPivot(ws_, P, q, s_new, rest);
      double* x = X.row(s_new).data();
      for (int j = 0; j <= s_new; ++j) x[j] = P[j * kLanes + q];
    }
    if (carry_t) {
      for (int c = 0; c < n; ++c) ws_.ib_t[c] = P[c * kLanes + lanes];
      t_done = true;
    }
  }
  slots += dense;
  target_done = t_done;
  return slots;
}

void ActiveSearch::solveImplicit(int slots, int identity_block, bool target_done) {
  const int n = ws_.n;
  const auto& X = ws_.ib_X;
  // Eq. (31) for every block at once: y_s = (e_s - X_s,<s y_<s) / X_ss; the
  // identity level takes what is left, the rest of y is 0 (minimum norm).
  auto& y = ws_.ib_y;
  for (int s = 0; s < slots; ++s) {
    const double t = ws_.rows[ws_.ib_slot_row[s]].target();
    y[s] = (t - X.row(s).head(s).dot(y.head(s))) / X(s, s);
  }
  if (identity_block >= 0) {
    if (!target_done) toCoordinates(ws_, slots, ws_.identity_target[identity_block / 2].data(), ws_.ib_t.data());
    y.tail(n - slots) = ws_.ib_t.tail(n - slots) / ws_.identity_coef[identity_block / 2];
  } else {
    y.tail(n - slots).setZero();
  }
  ws_.ib_w = y;
  fromCoordinates(ws_, slots, ws_.ib_w.data(), ws_.u);
}

bool ActiveSearch::certifyImplicit(int slots, int identity_block, int& release) {
  const int n = ws_.n, p = ws_.levels;
  const auto& X = ws_.ib_X;
  const auto& y = ws_.ib_y;
  auto& z = ws_.ib_z;
  const double ftol = opt_.feasibility_tolerance;
  release = -1;
  for (int k = 0; k < p; ++k) ws_.level_lambda[k].setZero();
  // Own rows of the other levels: exact (lambda = w = 0 up to rounding; this
  // factorisation has no N rows), beyond the tolerance a failed test.
  for (int s = 0; s < slots; ++s) {
    const int b = ws_.ib_slot_block[s];
    if (b % 2 == 0 || b == 2 * p) continue;
    const int g = ws_.ib_slot_row[s];
    const RowInfo& r = ws_.rows[g];
    const double w = X.row(s).head(s + 1).dot(y.head(s + 1)) - r.target();
    if (std::abs(w) > ftol * (1 + std::abs(r.target()))) return false;
    ws_.level_lambda[b / 2][g] = w;
  }
  const int id_level = identity_block >= 0 ? identity_block / 2 : -1;
  // Eq. (39) over every active row, X^T lambda = z from the last slot, for
  // the stage whose gradient is Y^T g = z; rows of levels below `stage`
  // with a wrong sign fail the test unless the identity level (the only
  // level in between with non-zero multipliers) needs them (IJRR 2014's
  // lexicographic rule, as wrongSignMultiplier); the worst one is `release`.
  auto backSubstituteAll = [&](int stage, Eigen::VectorXd* lambda) {
    double worst = 0.0;
    for (int s = slots - 1; s >= 0; --s) {
      const double lam = z[s] / X(s, s);
      z.head(s).noalias() -= lam * X.row(s).head(s).transpose();
      const int g = ws_.ib_slot_row[s];
      if (lambda) (*lambda)[g] = lam;
      if (!wrongSign(g, lam)) continue;
      // After the sign (most rows stop there): a row beyond its bound keeps its frozen slack.
      if (!heldAtBound(g, X.row(s).head(s + 1).dot(y.head(s + 1)))) continue;
      const RowInfo& r = ws_.rows[g];
      const bool needed = id_level >= 0 && r.level < id_level && id_level < stage &&
                          levelNeedsRow(id_level, g, kCertifyNeedShare);
      const double how_wrong = std::abs(lam) / std::max(r.norm, 1e-300);
      if (!needed && how_wrong > worst) {
        worst = how_wrong;
        release = g;
      }
    }
    return release < 0;
  };
  if (id_level >= 0) {
    // Own rows c u_j = t_j: lambda = w = c u - t; the gradient is -c w, whose
    // coordinates are -c (c y - Y^T t): zero on the identity level's columns.
    auto& lambda = ws_.level_lambda[id_level];
    const double c = ws_.identity_coef[id_level];
    for (const int g : ws_.blocks[identity_block].rows) {
      const RowInfo& r = ws_.rows[g];
      lambda[g] = c * ws_.u[r.bound_var] - r.lb;
    }
    z.head(slots) = -c * (c * y.head(slots) - ws_.ib_t.head(slots));
    current_level_ = id_level;
    if (!backSubstituteAll(id_level, &lambda)) return false;
  }
  if (min_norm_stage_) {
    z = -y;  // minimum-norm stage: objective 1/2 ||u||^2, the identity level's columns its own
    z.tail(n - slots).setZero();
    current_level_ = p;
    if (!backSubstituteAll(p, nullptr)) return false;
  }
  return true;
}

}  // namespace hqp::detail
