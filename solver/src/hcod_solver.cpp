#include "hqp/hcod_solver.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <new>
#include <string>

#include "hcod/active_search.hpp"
#include "hcod/equality_fast_path.hpp"
#include "hcod/stopwatch.hpp"
#include "hcod/workspace.hpp"

namespace hqp {

class HcodWorkspace : public detail::Workspace {};

namespace {

/// A level c I u = t over every variable (rows in any order) is recognised so
/// that its trivial decomposition is not computed (see Block::identity).
void detectScaledIdentity(detail::Workspace& ws, int k, const Level& L) {
  ws.identity_coef[k] = 0.0;
  if (L.rows() != ws.n) return;
  std::fill(ws.seen.begin(), ws.seen.end(), 0);
  const detail::RowInfo* rows = ws.rows.data() + ws.level_offset[k];
  const double c = rows[0].bound_coef;
  for (int i = 0; i < L.rows(); ++i) {
    const detail::RowInfo& r = rows[i];
    if (!r.equality || r.bound_var < 0 || r.bound_coef != c || ws.seen[r.bound_var]) return;
    ws.seen[r.bound_var] = 1;
    ws.identity_target[k][r.bound_var] = r.lb;
  }
  ws.identity_coef[k] = c;
}

/// Copies bounds, recognises simple-bound rows (one non-zero) and row norms.
/// Returns true when every row is an equality; all_finite is false when a
/// row norm is not finite (an entry is NaN or infinite, or the norm overflows).
/// An equality-only stack for the fast path (fast_equalities) stops after the
/// bounds: that path reads the levels' A itself and computes the row norms
/// (and their finiteness) on its own copy.
bool prepareRows(detail::Workspace& ws, const Problem& p, bool fast_equalities, bool& all_finite) {
  bool equality_only = true;
  all_finite = true;
  for (int k = 0; k < ws.levels; ++k) {
    const Level& L = p.levels[k];
    ws.level_inequalities[k] = 0;
    for (int i = 0; i < L.rows(); ++i) {
      detail::RowInfo& r = ws.rows[ws.level_offset[k] + i];
      r.level = k;
      r.row = i;
      r.lb = L.lb[i];
      r.ub = L.ub[i];
      r.equality = (r.lb == r.ub);
      equality_only = equality_only && r.equality;
      ws.level_inequalities[k] += !r.equality;
      r.block = -1;
      r.side = 0;
      r.bound_var = -1;
      r.bound_coef = 0;
    }
  }
  if (equality_only && fast_equalities) return true;
  // The problem's matrices are read once, below, often from memory (a stored
  // trajectory; ~23 KB for the humanoid stack): every cache line is requested
  // first, so that the misses overlap instead of waiting one after the other
  // behind the copy (measured 0.35-0.4 us of a 12 us time-warm humanoid step).
  for (int k = 0; k < ws.levels; ++k) {
    const char* a = reinterpret_cast<const char*>(p.levels[k].A.data());
    const std::size_t bytes = sizeof(double) * static_cast<std::size_t>(p.levels[k].A.size());
    for (std::size_t o = 0; o < bytes; o += 64) __builtin_prefetch(a + o, 0, 1);
  }
  for (int k = 0; k < ws.levels; ++k) {
    const Level& L = p.levels[k];
    const int m = L.rows();
    const Eigen::Index ls = L.A.outerStride();
    detail::RowInfo* rows = ws.rows.data() + ws.level_offset[k];
    // Norms and non-zeros of the rows, read along the source's columns
    // (column-major: contiguous, one vector operation per few rows). Then
    // only the rows with more than one non-zero are copied row-major: a simple
    // bound is read through bound_var and bound_coef, and a stack's bounds and
    // scaled-identity levels (posture, velocity: n rows of one entry) are
    // most of its entries (the humanoid stack: 66 of its 81 rows).
    // Four columns per pass (each row's accumulators are loaded and stored once
    // per four columns instead of once per column), the counts as doubles (one
    // vector width with the norms): 109k -> 100k instructions per humanoid
    // time-warm step (callgrind, the whole solve).
    double* __restrict norm2 = ws.prep_norm2.data();
    double* __restrict count = ws.prep_count.data();
    int* dense_rows = ws.prep_dense_rows.data();
    for (int i = 0; i < m; ++i) norm2[i] = 0.0, count[i] = 0.0;
    {
      // The squares are added in column order, as one column at a time would.
      auto nz = [](double x) { return x != 0.0 ? 1.0 : 0.0; };
      const double* a = L.A.data();
      int j = 0;
      for (; j + 4 <= ws.n; j += 4) {
        const double* __restrict c0 = a + static_cast<Eigen::Index>(j) * ls;
        const double* __restrict c1 = c0 + ls;
        const double* __restrict c2 = c1 + ls;
        const double* __restrict c3 = c2 + ls;
        for (int i = 0; i < m; ++i) {
          const double x0 = c0[i], x1 = c1[i], x2 = c2[i], x3 = c3[i];
          norm2[i] = norm2[i] + x0 * x0 + x1 * x1 + x2 * x2 + x3 * x3;
          count[i] += (nz(x0) + nz(x1)) + (nz(x2) + nz(x3));
        }
      }
      for (; j < ws.n; ++j) {
        const double* __restrict col = a + static_cast<Eigen::Index>(j) * ls;
        for (int i = 0; i < m; ++i) {
          norm2[i] += col[i] * col[i];
          count[i] += nz(col[i]);
        }
      }
    }
    int next_var = 0;  // bounds usually come in variable order: try the next variable first
    int dense = 0;     // rows to copy, their indices in dense_rows[0, dense)
    for (int i = 0; i < m; ++i) {
      detail::RowInfo& r = rows[i];
      all_finite = all_finite && std::isfinite(norm2[i]);
      r.norm = std::sqrt(norm2[i]);
      if (count[i] == 1.0) {
        int j = next_var < ws.n && L.A(i, next_var) != 0.0 ? next_var : 0;
        while (L.A(i, j) == 0.0) ++j;
        r.bound_var = j;
        r.bound_coef = L.A(i, j);
        next_var = j + 1;
      } else {
        dense_rows[dense++] = i;
      }
    }
    // Row-major copy of the other rows, the source read along its columns, 8
    // columns at a time: each source column is read contiguously and each row of
    // ws.A (in cache from solve to solve) receives 8 consecutive entries at once.
    // (Eigen's transposing assignment reads the source along its rows, one
    // cache line per entry: measured 2 us of a 10 us warm step; one column at
    // a time, each write went to another line: 0.25-0.3 us more per humanoid
    // or collision step with the problem in cache, as a control loop has it.)
    if (dense > 0) {
      const Eigen::Index ld = ws.A.outerStride();
      double* dst = ws.A.data() + static_cast<Eigen::Index>(ws.level_offset[k]) * ld;
      int j = 0;
      for (; j + 8 <= ws.n; j += 8) {
        const double* cols = L.A.data() + static_cast<Eigen::Index>(j) * ls;
        for (int c = 0; c < dense; ++c) {
          const int i = dense_rows[c];
          double* d = dst + i * ld + j;
          for (int q = 0; q < 8; ++q) d[q] = cols[q * ls + i];
        }
      }
      for (; j < ws.n; ++j) {
        const double* col = L.A.data() + static_cast<Eigen::Index>(j) * ls;
        for (int c = 0; c < dense; ++c) dst[dense_rows[c] * ld + j] = col[dense_rows[c]];
      }
    }
    detectScaledIdentity(ws, k, L);
    // A level of bounds or of dense rows only takes an 8-row kernel; a mixed level the loop.
    // (The dense kernel computes both products of every inactive row, where the loop skips a^T u
    // for rows moving away: with its accumulators spilled it lost from n = 50 on; in registers it
    // gains at every size, scale-50 -0.5 to -1.8 %, scale-100 -2.5 to -3.6 %, scale-200 -1.3 to
    // -2.3 %, twentieth session.)
    using W = detail::Workspace;
    ws.level_ratio_kernel[k] = m == 0 || ws.level_inequalities[k] == 0 ? W::kRatioRowLoop
                               : dense == 0                           ? W::kRatioBounds
                               : dense == m                           ? W::kRatioDense
                                                                      : W::kRatioRowLoop;
    if (ws.level_ratio_kernel[k] != W::kRatioRowLoop) {
      for (int i = 0; i < m; ++i) {
        const detail::RowInfo& r = rows[i];
        const int g = ws.level_offset[k] + i;
        ws.bnd_var[g] = r.bound_var;
        ws.bnd_coef[g] = r.bound_coef;
        ws.bnd_lb[g] = r.lb;
        ws.bnd_ub[g] = r.ub;
        ws.bnd_norm[g] = r.norm;
      }
    }
  }
  return equality_only;
}

/// Result::w from the prepared rows (as computeSlacks, which multiplies every
/// level's whole A): a simple bound is coef * u_j, another row a contiguous dot.
void workspaceSlacks(const detail::Workspace& ws, const Eigen::VectorXd& u, std::vector<Eigen::VectorXd>& w) {
  for (int k = 0; k < ws.levels; ++k) {
    for (int g = ws.level_offset[k]; g < ws.level_offset[k + 1]; ++g) {
      const detail::RowInfo& r = ws.rows[g];
      const double v = ws.rowDot(g, u);
      w[k][g - ws.level_offset[k]] = v < r.lb ? v - r.lb : (v > r.ub ? v - r.ub : 0.0);
    }
  }
}

void fillActiveSets(const detail::Workspace& ws, Result& res) {
  for (int k = 0; k < ws.levels; ++k) {
    res.active[k].clear();
    for (int g = ws.level_offset[k]; g < ws.level_offset[k + 1]; ++g) {
      const detail::RowInfo& r = ws.rows[g];
      if (r.block < 0) continue;
      res.active[k].push_back(ActiveRow{r.row, r.equality ? BoundSide::Equality
                                                          : (r.side < 0 ? BoundSide::Lower : BoundSide::Upper)});
    }
  }
}

void rememberActiveSets(detail::Workspace& ws) {
  for (std::size_t b = 0; b < ws.blocks.size(); ++b) {
    ws.memory[b].clear();
    for (int g : ws.blocks[b].rows) {
      const detail::RowInfo& r = ws.rows[g];
      if (r.equality) continue;
      const Level& L = ws.problem->levels[r.level];
      ws.memory[b].push_back({r.level, L.row_ids.empty() ? r.row : L.row_ids[r.row], r.side});
    }
  }
  ws.memory_valid = true;
}

}  // namespace

HcodSolver::HcodSolver(const SolverOptions& options)
    : options_(validOptions(options)), ws_(std::make_unique<HcodWorkspace>()) {}
HcodSolver::~HcodSolver() = default;

void HcodSolver::resize(const Problem& problem) { ws_->resize(problem); }

void HcodSolver::reset() {
  ws_->memory_valid = false;
  for (auto& m : ws_->memory) m.clear();
}

const Result& HcodSolver::solve(const Problem& problem) {
  const auto t_start = detail::Clock::now();
  Result& res = ws_->result;
  res.message.clear();
  auto refuse = [&](const ValidationError& error) -> const Result& {
    Result& r = ws_->result;  // not res: a failed sizing replaces the workspace
    r.status = Status::InvalidInput;
    r.message = error.message;
    r.iterations = 0;
    std::fill(r.stage_iterations.begin(), r.stage_iterations.end(), 0);
    r.warm_start = WarmStart::Cold;
    r.timings = {};
    reset();
    return r;
  };
  // A's entries are seen in the row norms prepareRows computes anyway (one
  // pass over A instead of two); validate() words a non-finite one below.
  // (The full check words the first error in problem order.)
  if (validate(problem, /*check_entries=*/false)) return refuse(*validate(problem));
  try {
    ws_->resize(problem);
  } catch (const std::bad_alloc&) {
    // validate() refuses a workspace beyond the machine's memory; a tighter
    // limit (ulimit -v, a container) can still fail an allocation here. The
    // half-sized workspace is replaced by an empty one.
    ws_ = std::make_unique<HcodWorkspace>();
    return refuse(ValidationError{-1, -1, "n",
                                  "field \"n\": out of memory while sizing the solver's workspace for n = " +
                                      std::to_string(problem.n)});
  }
  ws_->problem = &problem;
  ws_->t_decomposition = 0;
  ws_->t_warm = 0;
  // A row norm that is not finite: validate() names the entry; entries so
  // large that only the norm overflows are refused as such.
  auto refuseNonFinite = [&]() -> const Result& {
    if (auto error = validate(problem)) return refuse(*error);
    return refuse(ValidationError{-1, -1, "A", "a row's norm overflows (entries beyond 1e154)"});
  };
  bool all_finite = true;
  const bool equality_only = prepareRows(*ws_, problem, options_.damping == 0.0, all_finite);
  if (!all_finite) return refuseNonFinite();

  Status status;
  const bool equality_fast = equality_only && options_.damping == 0.0;
  res.warm_start = WarmStart::Cold;
  std::fill(res.stage_iterations.begin(), res.stage_iterations.end(), 0);
  if (equality_fast) {
    status = detail::solveEqualityOnly(*ws_, options_);
    if (status == Status::InvalidInput) return refuseNonFinite();
    ws_->iterations = 0;
    if (options_.compute_multipliers)
      for (int k = 0; k < ws_->levels; ++k) detail::equalityMultipliers(*ws_, k, res.lambda[k]);
  } else {
    const bool use_memory = !equality_only && options_.time_warm_start && ws_->memory_valid;
    detail::ActiveSearch search(*ws_, options_, use_memory);
    status = search.run();
    res.warm_start = search.warmStart();
    if (options_.compute_multipliers && status == Status::Optimal)
      for (int k = 0; k < ws_->levels; ++k) search.levelMultipliers(k, res.lambda[k]);
  }
  if (!ws_->u.allFinite()) {
    status = Status::NumericalError;
    res.message = "a non-finite number appeared during the solve";
  } else if (status == Status::MaxIterations) {
    res.message = "iteration cap reached; u is feasible for the levels solved so far";
  }
  res.status = status;
  res.u = ws_->u;
  res.iterations = ws_->iterations;
  if (!equality_only) {
    if (status == Status::Optimal && options_.time_warm_start) {
      rememberActiveSets(*ws_);
      ws_->u_previous = ws_->u;
    } else if (status != Status::Optimal) {
      reset();
    }
  }
  if (equality_fast) detail::equalitySlacks(*ws_, res.w);
  else workspaceSlacks(*ws_, res.u, res.w);
  fillActiveSets(*ws_, res);
  const double total_us = detail::usSince(t_start);
  res.timings.total_us = total_us;
  res.timings.decomposition_us = ws_->t_decomposition;
  res.timings.warm_start_us = ws_->t_warm;
  res.timings.active_search_us = options_.time_breakdown ? total_us - ws_->t_decomposition - ws_->t_warm : 0.0;
  return res;
}

}  // namespace hqp
