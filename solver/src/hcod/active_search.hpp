// The primal active-set search of the cascade (paper Sec. VIII, eq. 33-39),
// level after level on the HCOD (Sec. IX), with the level-to-level (Sec. X) and
// time (Sec. XI) warm starts, and a last minimum-norm stage.
#pragma once

#include <algorithm>
#include <cmath>

#include "hqp/options.hpp"
#include "stopwatch.hpp"
#include "workspace.hpp"

namespace hqp::detail {

inline int ownBlock(int k) { return 2 * k + 1; }
inline int preBlock(int k) { return 2 * k; }

class ActiveSearch {
 public:
  ActiveSearch(Workspace& ws, const SolverOptions& options, bool use_memory);

  /// Solves every level, then the minimum-norm stage when inequalities exist.
  Status run();

  /// What the time warm start did (valid after run()).
  WarmStart warmStart() const { return warm_start_; }

  /// Multipliers of level k's problem at the final point (Result::lambda[k]).
  void levelMultipliers(int k, Eigen::Ref<Eigen::VectorXd> lambda);

 private:
  /// k == levels: the minimum-norm stage. With continue_replayed, the stage's
  /// blocks and point are those left by the replay (see replayRemembered).
  Status solveLevel(int k, bool continue_replayed = false);
  /// Decomposes the remembered active set of every stage and certifies its
  /// solution (active_set_replay.cpp). Returns the first stage the search
  /// must still solve: all stages when the remembered set is optimal;
  /// otherwise the blocks from that stage on are left empty and ws.u is the
  /// optimum of the stages before it — or, with continue_replayed_ set, that
  /// stage's blocks are kept and ws.u is their point, feasible, where its
  /// search goes on.
  int replayRemembered();
  /// The remembered active set, loaded in the blocks, factorised with an
  /// implicit basis and certified, with a few guesses (implicit_replay.cpp).
  /// True: ws.u is the optimum, level_lambda holds every level's multipliers
  /// and the blocks hold the certified set; false: the blocks hold the
  /// remembered set again, ws.u = 0, nothing else but scratch was changed.
  bool replayImplicitBasis();
  /// The implicit replay's factorisation of the rows in the blocks: returns the
  /// number of rows ("slots"), -1 when one adds no rank. target_done: Y^T t of
  /// the identity level was computed on the way (ws.ib_t).
  int factorImplicit(int identity_block, bool& target_done);
  /// y and u = Y y of the factorised set (eq. 31 for every block at once).
  void solveImplicit(int slots, int identity_block, bool target_done);
  /// The implicit replay's tests: own rows exact, and the multipliers of the
  /// identity level and of the minimum-norm stage (signs and the
  /// lexicographic rule, as wrongSignMultiplier). Fills level_lambda. On a
  /// wrong sign, release is the worst row (-1 when an own row is not exact).
  bool certifyImplicit(int slots, int identity_block, int& release);
  /// The same set factorised in priority order with its N rows (conflicts)
  /// kept, a QR per block that has some (implicit_replay_hierarchical.cpp):
  /// returns the number of rows, -1 when a hard row adds no rank.
  int factorHierarchical(int identity_block);
  void solveHierarchical(int identity_block);
  /// Every stage's tests on that factorisation (as certifyImplicit).
  bool certifyHierarchical(int identity_block, int& release);
  /// Among the rows outside the own blocks of levels < `levels` violated at
  /// ws.u (relative to 1 + |bound|, beyond the feasibility tolerance), the
  /// one crossed first on the segment from the previous solve's optimum
  /// (ws.u_previous) to ws.u, the most violated among rows crossed at once;
  /// -1 when none is violated. `violated` receives how many there are.
  /// The rows of `released` (num_released of them) come after every other
  /// violated row.
  int firstCrossedRow(int levels, int& violated, const int* released = nullptr, int num_released = 0) const;
  /// Guesses (rows added, released, or released and added again) the implicit replay may try.
  static constexpr int kImplicitGuesses = 6;
  /// Appends the remembered rows of block b (levels <= max_level) that still
  /// exist and are not active yet; stops and returns false when the block's
  /// preallocated size would be exceeded.
  bool loadRemembered(int b, int max_level);
  /// Lowest level with a row outside the own blocks (inactive, or a hard row
  /// of a pre block) beyond its bounds at ws.u, among levels 0..levels-1;
  /// `levels` when there is none.
  int firstInfeasibleLevel(int levels) const;
  /// Row g's violation at ws.u relative to 1 + |bound| (0 for own rows, which
  /// may keep a slack): what firstInfeasibleLevel and firstCrossedRow test.
  double heldRowViolation(int g) const;
  void clearBlocksFrom(int first_block);
  /// A stage's start: its own rows (eq. 45) and its blocks, with the guess of
  /// the time warm start (or, level warm start off, the earlier stages' hard rows dropped).
  void prepareStage(int k, int pre, int last);
  void initialOwnRows(int k);
  bool tryHardGuess(int k, int pre, int own);
  /// ustar = LSE optimum of blocks from..last with the current point fixed
  /// before them and no component after them (eq. 31).
  /// own_t_ready (the search's loop): block `from`'s s = W_L^T (e - A u) is
  /// taken from ws.own_t when *own_t_ready, else computed, stored there and
  /// *own_t_ready set (cleared where it cannot be kept: identity, damping).
  void computeTarget(int from, int last, bool* own_t_ready = nullptr);
  void identityTarget(int b);  ///< computeTarget for a scaled-identity own block
  /// Largest step in [0, 1] along d keeping inactive rows of levels <= kmax feasible.
  double ratioTest(int kmax, int& blocking, signed char& side);
  /// Finds an active row whose multiplier has the wrong sign (eq. 38-39);
  /// returns its global index or -1. For own rows, flip tells that the row is
  /// beyond its other bound: switch sides instead of releasing it. need_share:
  /// levelNeedsRow's share (1 in the search, kCertifyNeedShare in a certificate).
  int wrongSignMultiplier(int own, int last_hard_block, bool& flip, double need_share = 1.0);
  /// The lexicographic rule's test (IJRR 2014): level lv's multiplier on hard
  /// row g (ws.level_lambda[lv]) is beyond `share` x multiplier_tolerance
  /// (x max(1, ||row||)): level lv needs the row, which may then not be
  /// released below it. The search releases with share 1 (rounding-level
  /// multipliers do not keep a row). The certificates (the replays) use
  /// kCertifyNeedShare: a row that a level needs by a multiplier inside the
  /// search's tolerance but above rounding is not condemned. In exact
  /// arithmetic any non-zero multiplier keeps the row; the search's tolerance
  /// may release it, and the hierarchy's exact point of the set without it
  /// then goes through its bound. Measured in the 1 kHz TALOS loop with the
  /// robot at rest at a joint limit (hand level multiplier -3.7e-10 or
  /// -9.96e-10): the search released the row at every step, the next step's
  /// replay found its point 2e-8 beyond the bound and searched again
  /// (9 iterations; 18 % of the cycles of a 30 s run).
  bool levelNeedsRow(int lv, int g, double share) const;
  /// An own block without dependent rows (m == r, W square) is met exactly by its stage's full
  /// step, A_own (u* - u) = W L L^-1 W^T (e - A_own u): the level's slacks, its gradient and
  /// every multiplier of it (eq. 38-39) are 0. Not with damping, whose step stops short, nor
  /// for a scaled-identity block (its dependent rows are not stored).
  bool metExactly(const Block& own) const { return !own.identity && own.m() == own.r && !(opt_.damping > 0); }
  static constexpr double kCertifyNeedShare = 1e-4;
  /// Returns whether ws.own_t is still own's W_L^T (e - A u) (own_t_ready on
  /// entry and own's W only rotated, along with it).
  bool activate(int g, signed char side, int k, int pre, int own, bool own_t_ready = false);
  void deactivate(int g, int own);
  /// Back-substitution of the multipliers of blocks last..0 for the gradient in ws.g.
  /// Calls visit(global_row, lambda) for every row of those blocks.
  template <typename Visit>
  void backSubstitute(int last, Visit&& visit);
  double violation(int g, double au) const;
  /// lam (for an own row: its slack w) has the sign that would release
  /// inequality row g from its side, beyond multiplier_tolerance x
  /// max(1, ||row||) (eq. 38-39). False for equality rows.
  /// (Inline: called for every active row of every multiplier test.)
  bool wrongSign(int g, double lam) const {
    const RowInfo& r = ws_.rows[g];
    if (r.equality) return false;
    const double scale = opt_.multiplier_tolerance * std::max(1.0, r.norm);
    return (r.side > 0 && lam < -scale) || (r.side < 0 && lam > scale);
  }
  /// Row g is at its bound at a^T u = au, within feasibility_tolerance (1 +
  /// |bound|): only such rows may be released; a row beyond it keeps its
  /// frozen slack (eq. 36).
  bool heldAtBound(int g, double au) const {
    return !(violation(g, au) > opt_.feasibility_tolerance * (1 + std::abs(ws_.rows[g].target())));
  }
  std::int64_t rowId(int g) const;
  int findRow(int level, std::int64_t id) const;

  Workspace& ws_;
  const SolverOptions& opt_;
  SplitTimer split_;  ///< ws.t_decomposition and ws.t_warm, with SolverOptions::time_breakdown
  bool use_memory_;
  int max_iterations_;
  bool bland_ = false;
  bool continue_replayed_ = false;
  bool implicit_certified_ = false;  ///< replayImplicitBasis succeeded: multipliers in level_lambda
  WarmStart warm_start_ = WarmStart::Cold;
  int current_level_ = 0;
  bool has_inequalities_ = false;
  /// The minimum-norm stage runs after the last level (stage ws.levels) only with inequalities
  /// (an equality stack's recursion is of minimum norm) and when the last level is not a scaled
  /// identity c I u = t over every variable (Block::identity: velocity minimisation, posture).
  /// Such a level's objective ||c u - t||^2 is strictly convex in u, so the lexicographic optimum
  /// is one point and the minimum-norm stage has nothing left to choose: it could only release
  /// hard rows that move nothing, at the cost of a back-substitution through every block.
  bool min_norm_stage_ = false;
  int stages() const { return min_norm_stage_ ? ws_.levels + 1 : ws_.levels; }
  /// The last level's stage was solved by this search: its final multiplier test left that
  /// level's multipliers at the optimum in ws.level_lambda (wrongSignMultiplier).
  bool last_level_lambda_kept_ = false;
  /// After the last level's stage: whether the minimum-norm stage would return at once, leaving
  /// u and the active set as they are. It does when the last level leaves no free column (its
  /// target is u) and every active inequality row at its bound belongs to a higher level and is
  /// needed by the last one (levelNeedsRow: the lexicographic rule then keeps it); it saves that
  /// stage's back-substitution through every block (the scale cases' dense last level).
  bool minimumNormStageMovesNothing() const;
  /// ws.own_res holds the own block's residuals at ws.u (solveLevel, computeTarget).
  bool own_res_ready_ = false;
  /// u has no component on the free columns Z (Z^T u = 0), so that computeTarget's
  /// "free part set to zero" has nothing to remove (it costs two n x nz products). span(Z)
  /// is the orthogonal complement of the active rows: activations only shrink it, and a step
  /// towards a target without a free part keeps Z^T u = 0. True from u = 0 and after every
  /// full step; false after a release (a freed column), a replay, or rows dropped.
  bool u_free_clear_ = false;
};

}  // namespace hqp::detail
