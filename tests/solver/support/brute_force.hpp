// Exact lexicographic optimum of a small HLSP (n <= 6, a few rows) by
// enumerating active sets; independent of the cascade and of the HCOD.
// Level by level (then an implicit last level "u = 0" for the minimum norm):
// every inequality row of levels 0..k is tried inactive, at its lower bound or
// at its upper bound; each choice is an LSE (paper eq. 5-6 / 40-42)
//   min ||A_S u - b_S||^2  s.t.  C_S u = d_S   (higher levels frozen, eq. 36)
// solved in minimum norm by dense SVD. Among the candidates that satisfy the
// higher levels' (frozen) rows, the one of least true violation of level k wins;
// its violation is then frozen. The minimum-norm optimum is always one of the
// candidates (the minimum-norm point of the optimal set solves the LSE of its
// own active set in minimum norm), so the enumeration is exact.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "hqp/problem.hpp"

namespace hqp::test {

struct BruteForceOptions {
  double feasibility_tolerance = 1e-9;  ///< candidates satisfy frozen rows within this * (1 + |bound|)
  double rank_threshold = 1e-10;        ///< singular values <= this * max(1, sigma_max) are zero
  long max_candidates = 2'000'000;      ///< per level; larger enumerations are refused (ok = false)
};

struct BruteForceResult {
  bool ok = false;
  std::string message;              ///< why not ok
  Eigen::VectorXd u;                ///< the minimum-norm lexicographic optimum
  std::vector<Eigen::VectorXd> w;   ///< its slacks per level (as Result::w)
  std::vector<double> optimum;      ///< ||w_k||^2 per level, then ||u||^2 (p + 1 entries)
  long candidates = 0;              ///< LSEs solved, all levels together
};

BruteForceResult bruteForceSolve(const Problem& problem, const BruteForceOptions& options = {});

}  // namespace hqp::test
