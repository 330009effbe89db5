// Random HLSPs with controlled rank deficiency, conflicts between levels and
// inequality activity, modelled on SOTH's unitTesting/RandomGenerator: level k's
// matrix is a free part of rank `rank_free` plus a part of rank `rank_linked`
// made of combinations of the rows of the levels above it,
//   A_k = X_k F_k + Y_k sum_{j<k} G_kj A_j,
// so that its rows depend exactly on higher levels (rank deficiency of the
// projected matrix J_k P_{k-1}, paper eq. 2). Targets come from a reference
// point u_ref plus noise: with conflict_noise = 0 every equality is
// compatible, with noise > 0 dependent rows conflict with higher levels.
// Every generator takes its seed explicitly (std::mt19937).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "hqp/problem.hpp"

namespace hqp::test {

struct RandomLevelSpec {
  int rows = 3;
  int rank_free = -1;      ///< rank of the part independent of higher levels (-1: rows)
  int rank_linked = 0;     ///< rank of the part built from higher levels' rows (ignored at the first level)
  double inequality_fraction = -1;  ///< share of inequality rows (-1: RandomHlspOptions::inequality_fraction)
};

struct RandomHlspOptions {
  int n = 8;
  std::vector<RandomLevelSpec> levels;  ///< highest priority first
  double inequality_fraction = 0.5;     ///< share of rows that are inequalities
  double two_sided_fraction = 0.3;      ///< share of inequality rows with both sides finite
  /// Probability that an inequality cuts u_ref (likely active at the optimum);
  /// the others hold u_ref with a margin (likely inactive).
  double activity = 0.5;
  double conflict_noise = 0.3;  ///< std. dev. of the noise added to targets (0: compatible stack)
  bool equality_only = false;   ///< every row an equality (no bounds level either)
  /// > 0: prepend a level of simple bounds lb_j <= u_j <= ub_j on this many
  /// variables (the first ones), half-widths uniform in [0.2, 1] (u_ref is in [-1, 1]).
  int bounds_level_vars = 0;
  bool normalize_rows = true;  ///< scale every row to unit norm (keeps the dependencies)
};

/// The random model behind a problem: factors, reference point and bound draws.
/// problem(t) rebuilds the problem with every factor moved smoothly by
/// drift * sin(t + phase) (drift = 0: the base problem), keeping the layout and the
/// rank structure, so that a sequence t = 0, dt, 2 dt, ... is a trajectory.
class RandomHlspModel {
 public:
  RandomHlspModel(const RandomHlspOptions& options, std::mt19937& rng, double drift = 0.0);
  /// present[k][i] == false drops row i of level k (row_ids keep the rows' identities).
  Problem problem(double t = 0.0, const std::vector<std::vector<bool>>* present = nullptr) const;
  const RandomHlspOptions& options() const { return options_; }
  int levelCount() const { return static_cast<int>(rows_.size()); }
  int levelRows(int k) const { return rows_[k]; }
  bool rowIsInequality(int k, int i) const { return bounds_[k][i].kind != 0; }

 private:
  struct Drifting {  // M(t) = M0 + drift * sin(t + phase) * M1
    Eigen::MatrixXd M0, M1;
    double phase = 0;
    Eigen::MatrixXd at(double t, double drift) const;
  };
  struct RowBounds {
    int kind = 0;          // 0 equality, 1 upper only, 2 lower only, 3 two-sided
    double offset = 0;     // from a_i u_ref to the (first) bound
    double width = 0;      // two-sided: ub - lb
  };
  RandomHlspOptions options_;
  double drift_ = 0;
  std::vector<int> rows_;                  // rows per level (bounds level included)
  std::vector<bool> is_bounds_level_;
  std::vector<Drifting> X_, F_, Y_;           // free part X F, linked part Y (sum_j G_kj A_j)
  std::vector<std::vector<Drifting>> G_;      // G_kj, j < k
  Drifting u_ref_;
  std::vector<std::vector<RowBounds>> bounds_;
  std::vector<Eigen::VectorXd> noise_;
};

/// One random problem.
Problem randomHlsp(const RandomHlspOptions& options, std::mt19937& rng);
Problem randomHlsp(const RandomHlspOptions& options, std::uint32_t seed);

/// A random layout in the spirit of SOTH's generateRandomProfile: n in
/// [n_min, n_max], 1 to 1 + n/4 levels (at most max_levels), rows per level
/// around 0.7 n / levels, random free and linked ranks (some levels rank
/// deficient, some full rank). Other options keep their defaults (equality_only as given).
RandomHlspOptions randomLayout(std::mt19937& rng, int n_min, int n_max, bool equality_only, int max_levels = 6);

struct RandomTrajectoryOptions {
  RandomHlspOptions problem;
  int steps = 100;
  double dt = 0.01;     ///< time step of problem(t); with drift = amplitude of the change
  double drift = 0.2;   ///< amplitude of the factors' smooth motion
  /// > 0: inequality rows may appear and disappear: at each step each of them
  /// toggles with this probability (rows keep stable row_ids: 1000 * level + row).
  double toggle_probability = 0.0;
};

/// A sequence of slowly changing problems with the same layout (or, with
/// toggle_probability > 0, the same layout up to inequality rows that come and go).
std::vector<Problem> randomTrajectory(const RandomTrajectoryOptions& options, std::mt19937& rng);
std::vector<Problem> randomTrajectory(const RandomTrajectoryOptions& options, std::uint32_t seed);

}  // namespace hqp::test
