// Baseline solvers, kept to be beaten and to cross-check the HCOD solver.
// They allocate freely and recompute everything at every call: they are
// references, not products.
#pragma once

#include "hqp/solver.hpp"

namespace hqp {

/// Classical recursion with SVD pseudo-inverses, paper eq. (2)-(3):
///   u_k = u_{k-1} + (J_k P_{k-1})^+ (e_k - J_k u_{k-1}),  P_k = P_{k-1} - (J_k P_{k-1})^+ J_k P_{k-1}.
/// Equality rows only (status Unsupported when a level holds an inequality row).
class SvdRecursionSolver final : public HlspSolver {
 public:
  explicit SvdRecursionSolver(const SolverOptions& options = {}) : options_(validOptions(options)) {}
  const Result& solve(const Problem& problem) override;
  const char* name() const override { return "svd"; }

 private:
  SolverOptions options_;
  Result result_;
};

/// The same recursion with complete orthogonal decompositions, eq. (12)-(15).
/// Equality rows only.
class CodRecursionSolver final : public HlspSolver {
 public:
  explicit CodRecursionSolver(const SolverOptions& options = {}) : options_(validOptions(options)) {}
  const Result& solve(const Problem& problem) override;
  const char* name() const override { return "cod"; }

 private:
  SolverOptions options_;
  Result result_;
};

/// The cascade of least-squares problems with inequality constraints
/// (eq. 33-36), each level solved from scratch by a dense primal active-set
/// QP that refactorises at every iteration ("from scratch" in the paper's
/// Fig. 1). Handles equalities and inequalities at any level; returns the
/// minimum-norm optimum. Independent of the HCOD code: tests use it as a reference.
class CascadeSolver final : public HlspSolver {
 public:
  explicit CascadeSolver(const SolverOptions& options = {}) : options_(validOptions(options)) {}
  const Result& solve(const Problem& problem) override;
  const char* name() const override { return "cascade"; }

 private:
  SolverOptions options_;
  Result result_;
};

}  // namespace hqp
