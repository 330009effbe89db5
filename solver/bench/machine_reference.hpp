// A measure of the machine beside the benchmark: Eigen's own dense factorisations of the
// stacked matrix of an equality stack, timed in this binary. The HCOD solve of the 36 x 6 stack
// factorises the same 36 x 36 matrix (and solves), so the ratio says how much of a time target
// is the processor's: the targets were set on one machine, and the project has moved
// between processors 1.5-1.9x apart (docs/solver.md).
#pragma once

#include "hqp/problem.hpp"

namespace hqp::bench {

struct DenseReference {
  int rows = 0, cols = 0;
  double householder_qr_us = 0;  ///< Eigen::HouseholderQR of J^T (the LQ of J), median
  double partial_piv_lu_us = 0;  ///< Eigen::PartialPivLU of J (square J only, else 0), median
  int samples = 0;
};

/// Times both factorisations of the problem's stacked A (every level, in order), `repeat`
/// times each or for at most max_seconds each.
DenseReference denseReference(const Problem& p, int repeat, double max_seconds);

}  // namespace hqp::bench
