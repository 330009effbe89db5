#include "baseline_common.hpp"

#include <sstream>

namespace hqp::baselines {

bool prepare(const Problem& problem, Result& result) {
  result = Result{};
  if (auto error = validate(problem)) {
    result.status = Status::InvalidInput;
    result.message = error->message;
    return false;
  }
  return true;
}

bool prepareEqualityOnly(const Problem& problem, Result& result) {
  if (!prepare(problem, result)) return false;
  for (int k = 0; k < static_cast<int>(problem.levels.size()); ++k) {
    const Level& level = problem.levels[k];
    for (int i = 0; i < level.rows(); ++i) {
      if (level.isEquality(i)) continue;
      std::ostringstream os;
      os << "level " << k;
      if (!level.name.empty()) os << " (\"" << level.name << "\")";
      os << ", row " << i << ": inequality row (lb = " << level.lb[i] << ", ub = " << level.ub[i]
         << "); this method solves equality rows only";
      result.status = Status::Unsupported;
      result.message = os.str();
      return false;
    }
  }
  return true;
}

void finishEqualityOnly(const Problem& problem, const Eigen::VectorXd& u, Result& result) {
  result.u = u;
  computeSlacks(problem, u, result.w);
  result.active.assign(problem.levels.size(), {});
  for (std::size_t k = 0; k < problem.levels.size(); ++k)
    for (int i = 0; i < problem.levels[k].rows(); ++i) result.active[k].push_back({i, BoundSide::Equality});
  result.iterations = 0;
  if (!u.allFinite()) {
    result.status = Status::NumericalError;
    result.message = "the solution holds a non-finite number";
  } else {
    result.status = Status::Optimal;
  }
}

}  // namespace hqp::baselines
