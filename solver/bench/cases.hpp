// Benchmark cases of hqp-bench (issue 2, "Benchmark"), generated
// deterministically from fixed seeds so that every run times the same problems:
//   paper-36x6    paper Sec. VI: 36 variables, 6 equality levels of 6 dense rows
//   paper-50      50 variables, equality levels of 3, 6, 6, 12, 50 rows (the last
//                 one over-determines the stack: it conflicts)
//   humanoid      36 variables: joint-limit bounds on 30 (level 1), CoM (3),
//                 feet (6), hand (6, sometimes out of reach), velocity (36 identity rows)
//   collision     the humanoid stack with 20 one-sided collision rows at level 2
//   scale-N       N variables: bounds on all (level 1), N/2 one-sided dense rows
//                 (level 2), equality levels of 6, 6 and N dense rows
// The humanoid and collision cases are 300-step trajectories (smoothly varying
// Jacobians and targets, bounds tightening as joints approach their limits):
// cold methods solve every step from scratch, the time warm start solves them in order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hqp/problem.hpp"

namespace hqp::bench {

struct BenchCase {
  std::string name;
  std::string description;
  /// Problems timed by every method. With trajectory == true they are the
  /// consecutive control steps of one trajectory (same layout).
  std::vector<Problem> problems;
  bool trajectory = false;
};

/// 36 variables, 6 levels of 6 random dense equality rows (full rank).
Problem paperStack36(std::uint32_t seed);
/// 50 variables, equality levels of 3, 6, 6, 12 and 50 random dense rows.
Problem paperStack50(std::uint32_t seed);

struct HumanoidOptions {
  int steps = 300;
  int collision_rows = 0;  ///< 0: the plain humanoid stack; 20: the collision case
  std::uint32_t seed = 1;
};
/// A humanoid-like trajectory (see the top of this file).
std::vector<Problem> humanoidTrajectory(const HumanoidOptions& options);

/// Scaling problem with n variables (see the top of this file).
Problem scalingProblem(int n, std::uint32_t seed);

/// Every built-in case, in the order they are printed.
std::vector<BenchCase> builtinCases(int trajectory_steps = 300);

}  // namespace hqp::bench
