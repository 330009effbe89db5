// The product: hierarchical least squares with equalities and inequalities at
// any level, by a primal active set on a hierarchized complete orthogonal
// decomposition (HCOD) that is updated, not recomputed, when the active set
// changes (Escande, Mansard, Wieber, ICRA 2010).
#pragma once

#include <memory>

#include "hqp/solver.hpp"

namespace hqp {

class HcodWorkspace;  // every buffer of the solve (defined in src/)

class HcodSolver final : public HlspSolver {
 public:
  explicit HcodSolver(const SolverOptions& options = {});
  ~HcodSolver() override;
  HcodSolver(const HcodSolver&) = delete;
  HcodSolver& operator=(const HcodSolver&) = delete;

  /// Sizes every buffer for this problem's layout (done by solve() when needed).
  void resize(const Problem& problem);
  const Result& solve(const Problem& problem) override;
  void reset() override;
  const char* name() const override { return "hcod"; }

  const SolverOptions& options() const { return options_; }
  /// std::invalid_argument (checkOptions) for options that cannot be used; the old ones are kept.
  void setOptions(const SolverOptions& options) { options_ = validOptions(options); }

 private:
  SolverOptions options_;
  std::unique_ptr<HcodWorkspace> ws_;
};

}  // namespace hqp
