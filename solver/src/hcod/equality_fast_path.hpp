// Equality-only stacks (paper Sec. VI): no active set, one pass of the fast
// recursion eq. (30)-(31) on the stacked rows.
#pragma once

#include "hqp/options.hpp"
#include "workspace.hpp"

namespace hqp::detail {

/// Solves a problem whose rows are all equalities; fills ws.u (minimum norm).
/// Returns Status::InvalidInput, without solving, when a row norm is not finite.
Status solveEqualityOnly(Workspace& ws, const SolverOptions& options);

/// Result::w after solveEqualityOnly (as computeSlacks, without its generic products).
void equalitySlacks(Workspace& ws, std::vector<Eigen::VectorXd>& w);

/// Multipliers of level k's problem (Result::lambda[k]) after solveEqualityOnly.
void equalityMultipliers(Workspace& ws, int k, Eigen::Ref<Eigen::VectorXd> lambda);

}  // namespace hqp::detail
