// Common interface of every HLSP solver of the library, so that tools, tests
// and benchmarks can switch methods by name.
#pragma once

#include <memory>
#include <string>

#include "hqp/options.hpp"
#include "hqp/problem.hpp"
#include "hqp/result.hpp"

namespace hqp {

class HlspSolver {
 public:
  virtual ~HlspSolver() = default;
  /// Solves the problem. The returned reference stays valid until the next call.
  /// Never throws for a bad problem: status InvalidInput with a message.
  virtual const Result& solve(const Problem& problem) = 0;
  /// Forgets any warm-start information (next solve is cold).
  virtual void reset() {}
  virtual const char* name() const = 0;
};

/// Methods: "hcod" (the product), "svd" (eq. 2-3, equalities only), "cod"
/// (eq. 12-15, equalities only), "cascade" (each level a QP solved from scratch).
/// Returns nullptr for an unknown name.
std::unique_ptr<HlspSolver> makeSolver(const std::string& method, const SolverOptions& options = {});

}  // namespace hqp
