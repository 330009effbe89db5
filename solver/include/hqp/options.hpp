// Every parameter of the solvers in one place, with its default.
#pragma once

#include <optional>
#include <string>

namespace hqp {

struct SolverOptions {
  /// Rank decisions: a pivot (diagonal of L) below rank_threshold * (1 + ||row||)
  /// counts as zero, i.e. the row is treated as linearly dependent on the rows
  /// of higher priority (it then adds a conflict, not a degree of freedom).
  double rank_threshold = 1e-9;
  /// A row counts as satisfied when its violation is below this (absolute, plus
  /// relative to |bound|), and as blocking when a step would exceed it.
  double feasibility_tolerance = 1e-9;
  /// Multipliers with the wrong sign by less than this are accepted.
  double multiplier_tolerance = 1e-9;
  /// Cap on active-set iterations for a whole solve (0: 10 * (rows + n) + 100).
  int max_iterations = 0;
  /// Tikhonov damping mu (0 = off, the default). When > 0 every level solves
  /// min ||w_k||^2 + mu^2 ||u_k - u_{k-1}||^2 in its free space: smoother near
  /// singularities, at the price of not reaching exact least violation.
  double damping = 0.0;
  /// Fill Result::lambda (multipliers of every level at the final point).
  bool compute_multipliers = true;
  /// Level-to-level warm start (paper Sec. X): level k starts from level k-1's
  /// optimum and active set. Off only to measure the "from scratch" cascade.
  bool level_warm_start = true;
  /// Time warm start (Sec. XI): a solve starts from the previous solve's
  /// active set and optimum when the problem layout is compatible.
  bool time_warm_start = true;
  /// Fill Result::timings' split (decomposition, warm start, active search), for profiling.
  /// It reads the clock around every update of the decomposition: 76 reads per cold
  /// solve of hqp-bench's collision case, 2.4 of its 57 us. Off: only total_us is measured
  /// and the split reads 0.
  bool time_breakdown = false;
};

/// Empty when every parameter can be used, else what is wrong with the first one that cannot
/// ("damping must be finite and >= 0, got -0.1"): tolerances, threshold and damping finite and
/// >= 0, max_iterations >= 0.
std::optional<std::string> checkOptions(const SolverOptions& options);

/// options, or std::invalid_argument with checkOptions' message. Every solver's constructor
/// takes its options through it: a negative damping was taken as none (and lost the equality
/// fast path), a negative cap as the default, a NaN tolerance made every comparison false.
const SolverOptions& validOptions(const SolverOptions& options);

}  // namespace hqp
