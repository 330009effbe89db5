// TEMPORARY stubs: the baselines helper replaces this file with the real solvers.
#include "hqp/baselines.hpp"
namespace hqp {
const Result& SvdRecursionSolver::solve(const Problem&) { result_.status = Status::Unsupported; return result_; }
const Result& CodRecursionSolver::solve(const Problem&) { result_.status = Status::Unsupported; return result_; }
const Result& CascadeSolver::solve(const Problem&) { result_.status = Status::Unsupported; return result_; }
}
