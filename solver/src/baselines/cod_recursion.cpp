// The hierarchical recursion with complete orthogonal decompositions instead
// of SVDs, paper eq. (12)-(15) in the projected form (26)-(31): the free space
// of levels 0..k-1 is kept as an orthonormal basis Z_{k-1} (n x f), so that
//   u_k = u_{k-1} + Z_{k-1} (J_k Z_{k-1})^+ (e_k - J_k u_{k-1})      (29)-(30)
// and the COD of the projected matrix (19),
//   J_k Z_{k-1} = V_k L_k Y_k^T,   V_k, Y_k with orthonormal columns, L_k r x r invertible,
// gives (J_k Z_{k-1})^+ = Y_k L_k^{-1} V_k^T (31) and Z_k = Z_{k-1} Z~_k, with
// Z~_k the orthonormal complement of Y_k (eq. 23).
// Our COD is built from two Householder QRs: a column-pivoted QR of
// (J_k Z_{k-1})^T gives Y_k, Z~_k and the rank r; a QR of the m x r remaining
// factor gives V_k and L_k (here upper triangular, the transpose of the paper's
// lower-triangular convention). Rank decision: a pivot |R_ii| counts as zero
// unless it is above options.rank_threshold * ||J_k||_F.
#include <Eigen/QR>
#include <chrono>

#include "baseline_common.hpp"
#include "hqp/baselines.hpp"

namespace hqp {

namespace {

/// COD of M (m x c): M = V L Y^T with L r x r upper triangular invertible.
struct Cod {
  int rank = 0;
  Eigen::MatrixXd V;      ///< m x r, orthonormal columns
  Eigen::MatrixXd L;      ///< r x r, upper triangular
  Eigen::MatrixXd Y;      ///< c x r, orthonormal basis of the row space of M
  Eigen::MatrixXd Znull;  ///< c x (c - r), orthonormal basis of the kernel of M
};

Cod completeOrthogonalDecomposition(const Eigen::MatrixXd& M, double threshold) {
  const Eigen::Index m = M.rows(), c = M.cols();
  Cod cod;
  // M^T Pi = Q R: the first r columns of Q span the row space of M.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M.transpose());
  const Eigen::MatrixXd R = qr.matrixQR().triangularView<Eigen::Upper>();
  const Eigen::Index diag = std::min(m, c);
  while (cod.rank < diag && std::abs(R(cod.rank, cod.rank)) > threshold) ++cod.rank;
  const int r = cod.rank;
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(c, c);
  cod.Y = Q.leftCols(r);
  cod.Znull = Q.rightCols(c - r);
  // M = Pi R^T Q^T ~ (Pi R_1^T) Y^T with R_1 the first r rows of R (m x r after transposition).
  const Eigen::MatrixXd B = qr.colsPermutation() * R.topRows(r).transpose();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr2(B);
  cod.V = qr2.householderQ() * Eigen::MatrixXd::Identity(m, r);
  cod.L = qr2.matrixQR().topRows(r).triangularView<Eigen::Upper>();
  return cod;
}

}  // namespace

const Result& CodRecursionSolver::solve(const Problem& problem) {
  if (!baselines::prepareEqualityOnly(problem, result_)) return result_;
  const auto start = std::chrono::steady_clock::now();

  const int n = problem.n;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd Z = Eigen::MatrixXd::Identity(n, n);  // Z_{-1}: all of R^n is free
  for (const Level& level : problem.levels) {
    if (level.rows() == 0 || Z.cols() == 0) continue;
    const Eigen::MatrixXd& J = level.A;
    const Cod cod = completeOrthogonalDecomposition(J * Z, options_.rank_threshold * J.norm());  // (19)
    if (cod.rank > 0) {
      const Eigen::VectorXd y = cod.L.triangularView<Eigen::Upper>().solve(cod.V.transpose() * (level.lb - J * u));
      u += Z * (cod.Y * y);  // (31)
    }
    Z = Z * cod.Znull;  // (23): Z_k = Z_{k-1} Z~_k
  }

  result_.timings.total_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  baselines::finishEqualityOnly(problem, u, result_);
  return result_;
}

}  // namespace hqp
