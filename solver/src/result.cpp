#include "hqp/result.hpp"

#include "hqp/problem.hpp"

namespace hqp {

const char* toString(Status s) {
  switch (s) {
    case Status::Optimal: return "optimal";
    case Status::MaxIterations: return "max_iterations";
    case Status::InvalidInput: return "invalid_input";
    case Status::Unsupported: return "unsupported";
    case Status::NumericalError: return "numerical_error";
  }
  return "unknown";
}

void computeSlacks(const Problem& problem, const Eigen::VectorXd& u, std::vector<Eigen::VectorXd>& w) {
  w.resize(problem.levels.size());
  for (std::size_t k = 0; k < problem.levels.size(); ++k) {
    const Level& L = problem.levels[k];
    w[k].resize(L.rows());
    if (L.rows() == 0) continue;
    w[k].noalias() = L.A * u;  // one matrix-vector product, then the clamp in place
    for (int i = 0; i < L.rows(); ++i) {
      const double v = w[k][i];
      w[k][i] = v < L.lb[i] ? v - L.lb[i] : (v > L.ub[i] ? v - L.ub[i] : 0.0);
    }
  }
}

}  // namespace hqp
