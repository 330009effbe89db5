// TEMPORARY stub so that the library links while the HCOD is written.
#include "hqp/hcod_solver.hpp"

namespace hqp {
class HcodWorkspace { public: Result result; };
HcodSolver::HcodSolver(const SolverOptions& options) : options_(options), ws_(std::make_unique<HcodWorkspace>()) {}
HcodSolver::~HcodSolver() = default;
void HcodSolver::resize(const Problem&) {}
void HcodSolver::reset() {}
const Result& HcodSolver::solve(const Problem&) {
  ws_->result.status = Status::Unsupported;
  ws_->result.message = "HCOD solver not implemented yet";
  return ws_->result;
}
}  // namespace hqp
