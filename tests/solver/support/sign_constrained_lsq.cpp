#include "sign_constrained_lsq.hpp"

#include <Eigen/SVD>
#include <algorithm>

namespace hqp::test {

namespace {

/// Minimum-norm least squares on the columns in `passive` (others stay 0).
Eigen::VectorXd solveOnColumns(const Eigen::Ref<const Eigen::MatrixXd>& G, const Eigen::Ref<const Eigen::VectorXd>& b,
                               const std::vector<bool>& passive) {
  std::vector<Eigen::Index> cols;
  for (Eigen::Index j = 0; j < G.cols(); ++j) if (passive[j]) cols.push_back(j);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(G.cols());
  if (cols.empty() || G.rows() == 0) return x;
  Eigen::MatrixXd Gp(G.rows(), cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c) Gp.col(c) = G.col(cols[c]);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Gp, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-12);
  const Eigen::VectorXd xp = svd.solve(b);
  for (std::size_t c = 0; c < cols.size(); ++c) x[cols[c]] = xp[c];
  return x;
}

}  // namespace

SignConstrainedLsq solveSignConstrainedLsq(const Eigen::Ref<const Eigen::MatrixXd>& G,
                                           const Eigen::Ref<const Eigen::VectorXd>& b,
                                           const std::vector<bool>& nonnegative) {
  const Eigen::Index m = G.cols();
  SignConstrainedLsq out;
  std::vector<bool> passive(m);
  for (Eigen::Index j = 0; j < m; ++j) passive[j] = !nonnegative[j];  // free unknowns are always passive
  out.x = solveOnColumns(G, b, passive);
  const int cap = 3 * static_cast<int>(m) + 30;
  const double gradient_tolerance = 1e-13 * (1.0 + G.norm() * b.norm());
  // A column whose least-squares value comes out <= 0 as soon as it enters
  // (nearly in the span of the passive columns: the SVD drops that part) would
  // leave at once and enter again forever; it is left out until x moves.
  std::vector<bool> refused(m, false);
  while (true) {
    const Eigen::VectorXd gradient = G.transpose() * (b - G * out.x);
    Eigen::Index enter = -1;
    for (Eigen::Index j = 0; j < m; ++j)
      if (nonnegative[j] && !passive[j] && !refused[j] && gradient[j] > gradient_tolerance &&
          (enter < 0 || gradient[j] > gradient[enter]))
        enter = j;
    if (enter < 0) break;
    passive[enter] = true;
    Eigen::VectorXd z = solveOnColumns(G, b, passive);
    if (z[enter] <= 0.0) {
      passive[enter] = false;
      refused[enter] = true;
      continue;  // at most m refusals before x moves: not counted
    }
    if (++out.iterations > cap) { out.converged = false; break; }
    std::fill(refused.begin(), refused.end(), false);
    for (int inner = 0; inner <= static_cast<int>(m); ++inner) {  // restore feasibility (inner loop)
      if (inner > 0) z = solveOnColumns(G, b, passive);
      double alpha = 1.0;
      for (Eigen::Index j = 0; j < m; ++j)
        if (nonnegative[j] && passive[j] && z[j] < 0.0) alpha = std::min(alpha, out.x[j] / (out.x[j] - z[j]));
      out.x += alpha * (z - out.x);
      if (alpha >= 1.0) break;
      for (Eigen::Index j = 0; j < m; ++j)
        if (nonnegative[j] && passive[j] && out.x[j] <= 1e-15) { passive[j] = false; out.x[j] = 0.0; }
    }
  }
  for (Eigen::Index j = 0; j < m; ++j) if (nonnegative[j]) out.x[j] = std::max(0.0, out.x[j]);
  out.residual = (G * out.x - b).norm();
  return out;
}

}  // namespace hqp::test
