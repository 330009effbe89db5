#include "hqp/baselines.hpp"
#include "hqp/hcod_solver.hpp"
#include "hqp/solver.hpp"

namespace hqp {

std::unique_ptr<HlspSolver> makeSolver(const std::string& method, const SolverOptions& options) {
  if (method == "hcod") return std::make_unique<HcodSolver>(options);
  if (method == "svd") return std::make_unique<SvdRecursionSolver>(options);
  if (method == "cod") return std::make_unique<CodRecursionSolver>(options);
  if (method == "cascade") return std::make_unique<CascadeSolver>(options);
  return nullptr;
}

}  // namespace hqp
