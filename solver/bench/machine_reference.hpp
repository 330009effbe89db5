// A measure of the machine beside the benchmark: Eigen's own dense factorisations of the
// stacked matrix of an equality stack, timed in this binary. The HCOD solve of the 36 x 6 stack
// factorises the same 36 x 36 matrix (and solves), so the ratio says how much of a time target
// is the processor's: the targets were set on one machine, and the project has moved
// between processors 1.5-1.9x apart (docs/solver.md).
//
// This VM's speed also swings up to 1.7x within a run, for seconds at a time, so a ratio of two
// medians timed one after the other can be off by that much. interleavedMicroseconds() times
// several calls in turn, one call each per round: every round sees one phase of the machine,
// and the median of the per-round ratios is the ratio without the swing.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "hqp/problem.hpp"

namespace hqp::bench {

/// The problem's stacked A (every level, in order) and Eigen's factorisations of it, sized once.
class DenseFactorisations {
 public:
  explicit DenseFactorisations(const Problem& p);
  int rows() const { return static_cast<int>(J_.rows()); }
  int cols() const { return static_cast<int>(J_.cols()); }
  bool square() const { return J_.rows() == J_.cols(); }
  void householderQr();  ///< Eigen::HouseholderQR of J^T (the LQ of J)
  void partialPivLu();   ///< Eigen::PartialPivLU of J (square J only)

 private:
  Eigen::MatrixXd J_, Jt_;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  volatile double sink_ = 0;  // the factors are read, so that the work cannot be optimised away
};

struct DenseReference {
  int rows = 0, cols = 0;
  double householder_qr_us = 0;  ///< Eigen::HouseholderQR of J^T (the LQ of J), median
  double partial_piv_lu_us = 0;  ///< Eigen::PartialPivLU of J (square J only, else 0), median
  int samples = 0;
};

/// Times both factorisations of the problem's stacked A, `repeat` times each or for at most
/// max_seconds each.
DenseReference denseReference(const Problem& p, int repeat, double max_seconds);

/// times[i][r]: call i's time in round r [us]. Each round runs every call once, in order;
/// `rounds` rounds (at least 10), or fewer when max_seconds have passed. Ten untimed rounds first.
std::vector<std::vector<double>> interleavedMicroseconds(const std::vector<std::function<void()>>& calls, int rounds,
                                                         double max_seconds);

/// The median of a[r] / b[r] over the rounds.
double medianRatio(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace hqp::bench
