// Classical hierarchical inverse kinematics by SVD pseudo-inverses, paper
// eq. (2)-(3), with the projector P kept explicitly (n x n):
//   u_k = u_{k-1} + (J_k P_{k-1})^+ (e_k - J_k u_{k-1})        (2)
//   P_k = P_{k-1} - (J_k P_{k-1})^+ (J_k P_{k-1})               (3)
// Rank decision: a singular value of J_k P_{k-1} counts as zero unless it is
// above options.rank_threshold * sigma_max(J_k) (largest singular value of the
// level's own, unprojected matrix, so that a row fully dependent on higher
// levels is recognised as such even though its projection is tiny).
#include <Eigen/SVD>
#include <chrono>

#include "baseline_common.hpp"
#include "hqp/baselines.hpp"

namespace hqp {

namespace {

/// Pseudo-inverse of M from its SVD, singular values <= threshold dropped.
Eigen::MatrixXd pseudoInverse(const Eigen::MatrixXd& M, double threshold) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::VectorXd s_inv = Eigen::VectorXd::Zero(s.size());
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s[i] > threshold) s_inv[i] = 1.0 / s[i];
  return svd.matrixV() * s_inv.asDiagonal() * svd.matrixU().transpose();
}

double largestSingularValue(const Eigen::MatrixXd& J) {
  if (J.size() == 0) return 0.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  return svd.singularValues()[0];
}

}  // namespace

const Result& SvdRecursionSolver::solve(const Problem& problem) {
  if (!baselines::prepareEqualityOnly(problem, result_)) return result_;
  const auto start = std::chrono::steady_clock::now();

  const int n = problem.n;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n);
  for (const Level& level : problem.levels) {
    if (level.rows() == 0) continue;
    const Eigen::MatrixXd& J = level.A;
    const Eigen::MatrixXd JP = J * P;
    const Eigen::MatrixXd JP_pinv = pseudoInverse(JP, options_.rank_threshold * largestSingularValue(J));
    u += JP_pinv * (level.lb - J * u);  // (2), e_k = lb = ub
    P -= JP_pinv * JP;                  // (3)
  }

  result_.timings.total_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  baselines::finishEqualityOnly(problem, u, result_);
  return result_;
}

}  // namespace hqp
