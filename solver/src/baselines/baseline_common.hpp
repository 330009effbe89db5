// Bookkeeping shared by the baseline solvers (input checks, filling Result).
// Internal to src/baselines/.
#pragma once

#include "hqp/problem.hpp"
#include "hqp/result.hpp"

namespace hqp::baselines {

/// Clears `result`, then refuses invalid problems (InvalidInput, message of
/// hqp::validate). Returns false when the solve must stop.
bool prepare(const Problem& problem, Result& result);

/// prepare(), then refuses any inequality row (Unsupported, naming level and
/// row): the recursions (2)-(3) and (12)-(15) solve equality stacks only.
bool prepareEqualityOnly(const Problem& problem, Result& result);

/// Stores u, its slacks w (computeSlacks) and, every row being an equality,
/// the full active set; status Optimal, or NumericalError if u is not finite.
void finishEqualityOnly(const Problem& problem, const Eigen::VectorXd& u, Result& result);

}  // namespace hqp::baselines
