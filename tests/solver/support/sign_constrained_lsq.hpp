// Least squares with sign constraints on some unknowns (an NNLS with free
// variables), by the Lawson-Hanson active-set method:
//   min_x ||G x - b||   s.t.  x_i >= 0 for every i with nonnegative[i].
// Used by the KKT certificate to find multipliers; independent of every solver.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace hqp::test {

struct SignConstrainedLsq {
  Eigen::VectorXd x;
  double residual = 0;  ///< ||G x - b||
  int iterations = 0;
  bool converged = true;  ///< false: iteration cap hit (x is still sign-feasible; residual an upper bound)
};

SignConstrainedLsq solveSignConstrainedLsq(const Eigen::Ref<const Eigen::MatrixXd>& G,
                                           const Eigen::Ref<const Eigen::VectorXd>& b,
                                           const std::vector<bool>& nonnegative);

}  // namespace hqp::test
