// No heap allocation inside a warm-started solve once the problem has been
// sized (issue 2, item 9). This binary replaces the global operator new/delete
// (plain, array, nothrow, sized and aligned variants) and, because Eigen
// allocates with std::malloc rather than operator new, the C allocation
// functions too (malloc, calloc, realloc, free, aligned_alloc, posix_memalign,
// memalign), forwarding to glibc's __libc_* functions. While counting is on,
// every allocation increments a counter, and the first one records a backtrace
// (glibc backtrace(), into a static buffer) that the failure message prints,
// resolved with addr2line when it is available.
//
// Protocol: solve step 0 (sizing), solve step 1 (a warm-started solve of a
// slightly changed problem with the same layout), then count the allocations
// inside the warm-started solves of the following steps. The problems are all
// built beforehand: only solve() runs while counting.
#include <gtest/gtest.h>

#include <dlfcn.h>
#include <execinfo.h>
#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "hqp/hcod_solver.hpp"
#include "random_hlsp.hpp"

// ------------------------------------------------------------ the hooks

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* __libc_memalign(std::size_t, std::size_t);
}

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
thread_local bool t_in_hook = false;  // backtrace() itself may allocate
constexpr int kMaxFrames = 48;
void* g_first_frames[kMaxFrames];
int g_first_depth = 0;
std::size_t g_first_size = 0;

void noteAllocation(std::size_t size) {
  if (!g_counting.load(std::memory_order_relaxed) || t_in_hook) return;
  t_in_hook = true;
  if (g_allocations.fetch_add(1) == 0) {
    g_first_size = size;
    g_first_depth = backtrace(g_first_frames, kMaxFrames);
  }
  t_in_hook = false;
}

void* allocate(std::size_t size) {
  noteAllocation(size);
  void* p = __libc_malloc(size ? size : 1);
  if (!p) throw std::bad_alloc();
  return p;
}

void* allocateAligned(std::size_t size, std::size_t alignment) {
  noteAllocation(size);
  void* p = __libc_memalign(alignment, size ? size : 1);
  if (!p) throw std::bad_alloc();
  return p;
}

}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  noteAllocation(size);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  noteAllocation(count * size);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  noteAllocation(size);
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  noteAllocation(size);
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  noteAllocation(size);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  noteAllocation(size);
  void* p = __libc_memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  noteAllocation(size);
  return __libc_malloc(size ? size : 1);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  noteAllocation(size);
  return __libc_malloc(size ? size : 1);
}
void* operator new(std::size_t size, std::align_val_t a) { return allocateAligned(size, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return allocateAligned(size, static_cast<std::size_t>(a)); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  noteAllocation(size);
  return __libc_memalign(static_cast<std::size_t>(a), size ? size : 1);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  noteAllocation(size);
  return __libc_memalign(static_cast<std::size_t>(a), size ? size : 1);
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }

namespace hqp::test {
namespace {

/// Counts the allocations of the code run between construction and stop().
class AllocationCounter {
 public:
  AllocationCounter() {
    g_first_depth = 0;
    g_allocations.store(0);
    g_counting.store(true);
  }
  long stop() {
    g_counting.store(false);
    return g_allocations.load();
  }
  ~AllocationCounter() { g_counting.store(false); }
};

/// The first counted allocation's call stack, resolved with addr2line when possible.
std::string firstAllocationTrace() {
  if (g_first_depth == 0) return "(no backtrace recorded)";
  std::string out = "first allocation: " + std::to_string(g_first_size) + " bytes, call stack:\n";
  char** symbols = backtrace_symbols(g_first_frames, g_first_depth);
  for (int i = 0; i < g_first_depth; ++i) {
    Dl_info info{};
    std::string line = symbols ? symbols[i] : "?";
    if (dladdr(g_first_frames[i], &info) && info.dli_fname) {
      const auto offset = reinterpret_cast<std::uintptr_t>(g_first_frames[i]) - reinterpret_cast<std::uintptr_t>(info.dli_fbase) - 1;
      char command[1024];
      std::snprintf(command, sizeof command, "addr2line -C -f -i -p -e '%s' 0x%lx 2>/dev/null", info.dli_fname,
                    static_cast<unsigned long>(offset));
      if (FILE* f = popen(command, "r")) {
        char buf[1024];
        std::string resolved;
        while (std::fgets(buf, sizeof buf, f)) resolved += buf;
        pclose(f);
        if (!resolved.empty() && resolved.find("??") != 0) line += "  ->  " + resolved;
      }
    }
    out += "  #" + std::to_string(i) + " " + line + (line.empty() || line.back() != '\n' ? "\n" : "");
  }
  std::free(symbols);
  return out;
}

std::vector<Problem> humanoidSteps(int steps, std::uint32_t seed);

TEST(NoAllocation, HooksCountAllocations) {
  // The hooks themselves work: operator new, Eigen (std::malloc) and malloc are counted.
  static void* volatile sink[3];
  AllocationCounter counter;
  int* p = new int(3);
  sink[0] = p;
  Eigen::VectorXd v(100);
  sink[1] = v.data();
  void* m = std::malloc(10);
  sink[2] = m;
  const long counted = counter.stop();
  v.setOnes();
  EXPECT_GT(v.sum(), 0);
  delete p;
  std::free(m);
  EXPECT_EQ(counted, 3);
  EXPECT_NE(sink[0], nullptr);
}

TEST(NoAllocation, HooksSeeTheSolversAllocations) {
  // Positive control: a fresh solver sizing itself does allocate, and the
  // hooks see it (through Eigen's std::malloc as well as operator new).
  const std::vector<Problem> steps = humanoidSteps(1, 1);
  HcodSolver solver;
  AllocationCounter counter;
  const Result& r = solver.solve(steps[0]);
  const long counted = counter.stop();
  EXPECT_EQ(r.status, Status::Optimal);
  EXPECT_GT(counted, 10);
}

/// Humanoid-like stack (n = 36): joint-limit bounds on 30 variables, 20
/// one-sided collision-like inequalities (several active), feet (6), CoM (3),
/// hand (6, out of reach part of the time: conflicting), posture (36, c I u = t).
std::vector<Problem> humanoidSteps(int steps, std::uint32_t seed) {
  hqp::test::RandomTrajectoryOptions t;
  t.problem.n = 36;
  t.problem.bounds_level_vars = 30;
  t.problem.levels = {{20, 20, 0, 1.0}, {6, 6, 0, 0.0}, {3, 3, 0, 0.0}, {6, 5, 1, 0.0}};
  t.problem.two_sided_fraction = 0.0;
  t.problem.activity = 0.35;
  t.problem.conflict_noise = 0.5;
  t.steps = steps;
  t.dt = 0.02;
  t.drift = 0.3;
  std::vector<Problem> traj = hqp::test::randomTrajectory(t, seed);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 0.3);
  Eigen::VectorXd posture(36);
  for (int j = 0; j < 36; ++j) posture[j] = g(rng);
  for (std::size_t s = 0; s < traj.size(); ++s) {
    Level L("posture", 36);
    L.A = Eigen::MatrixXd::Identity(36, 36);
    L.lb = posture * (1.0 + 0.1 * std::sin(0.05 * s));
    L.ub = L.lb;
    traj[s].levels.push_back(std::move(L));
  }
  return traj;
}

std::vector<Problem> equalitySteps(int n, const std::vector<hqp::test::RandomLevelSpec>& levels, int steps,
                                   std::uint32_t seed) {
  hqp::test::RandomTrajectoryOptions t;
  t.problem.n = n;
  t.problem.levels = levels;
  t.problem.equality_only = true;
  t.problem.conflict_noise = 0.2;
  t.steps = steps;
  t.drift = 0.3;
  return hqp::test::randomTrajectory(t, seed);
}

struct CountReport {
  long allocations = 0;
  int solves = 0;
  int not_optimal = 0;
  int steps_with_allocations = 0;
  int first_step = -1;
  int active_inequalities_min = 1 << 30, active_inequalities_max = 0;
  std::string trace;
};

CountReport countAlongTrajectory(const std::vector<Problem>& steps, const SolverOptions& options = {}) {
  CountReport rep;
  HcodSolver solver(options);
  // Sizing solve, then a warm-started solve of a slightly changed problem.
  EXPECT_EQ(solver.solve(steps[0]).status, Status::Optimal);
  EXPECT_EQ(solver.solve(steps[1]).status, Status::Optimal);
  for (std::size_t s = 2; s < steps.size(); ++s) {
    AllocationCounter counter;
    const Result& r = solver.solve(steps[s]);
    const long n = counter.stop();
    ++rep.solves;
    if (r.status != Status::Optimal) ++rep.not_optimal;
    if (n > 0) {
      if (rep.first_step < 0) {
        rep.first_step = static_cast<int>(s);
        rep.trace = firstAllocationTrace();
      }
      ++rep.steps_with_allocations;
      rep.allocations += n;
    }
    int active = 0;
    for (const auto& lv : r.active)
      for (const ActiveRow& a : lv) active += a.side != BoundSide::Equality;
    rep.active_inequalities_min = std::min(rep.active_inequalities_min, active);
    rep.active_inequalities_max = std::max(rep.active_inequalities_max, active);
  }
  return rep;
}

void expectNoAllocation(const CountReport& rep, const std::string& what) {
  EXPECT_EQ(rep.not_optimal, 0) << what;
  EXPECT_EQ(rep.allocations, 0) << what << ": " << rep.allocations << " allocations in " << rep.steps_with_allocations
                                << " of " << rep.solves << " warm-started solves (first at step " << rep.first_step
                                << ")\n"
                                << rep.trace;
}

TEST(NoAllocation, WarmStartedHumanoidWithActiveInequalities) {
  const std::vector<Problem> steps = humanoidSteps(200, 1);
  const CountReport rep = countAlongTrajectory(steps);
  EXPECT_GE(rep.active_inequalities_min, 1) << "the inequalities must be active";
  EXPECT_GT(rep.active_inequalities_max, 3);
  expectNoAllocation(rep, "humanoid");
}

TEST(NoAllocation, WarmStartedHumanoidOtherSeeds) {
  for (std::uint32_t seed : {2u, 3u, 4u}) {
    const CountReport rep = countAlongTrajectory(humanoidSteps(100, seed));
    expectNoAllocation(rep, "humanoid seed " + std::to_string(seed));
  }
}

TEST(NoAllocation, WarmStartedMixedStackWithBoundsAndTwoSidedRows) {
  hqp::test::RandomTrajectoryOptions t;
  t.problem.n = 25;
  t.problem.bounds_level_vars = 25;
  t.problem.levels = {{8, 6, 0, 0.5}, {6, 3, 2, 0.5}, {10, 6, 4, 0.6}};
  t.problem.two_sided_fraction = 0.5;
  t.problem.activity = 0.6;
  t.steps = 150;
  t.drift = 0.3;
  const CountReport rep = countAlongTrajectory(hqp::test::randomTrajectory(t, std::uint32_t{8}));
  EXPECT_GT(rep.active_inequalities_max, 0);
  expectNoAllocation(rep, "mixed stack");
}

TEST(NoAllocation, EqualityOnlyStack) {
  // The paper's Sec. VI stack (36 variables, 6 tasks of 6 rows) and a
  // rank-deficient 50-variable stack (3, 6, 6, 12, 50 rows).
  expectNoAllocation(countAlongTrajectory(equalitySteps(36, {{6, 6, 0}, {6, 6, 0}, {6, 6, 0}, {6, 6, 0}, {6, 6, 0}, {6, 6, 0}}, 100, 5)),
                     "6x6 equality stack");
  expectNoAllocation(countAlongTrajectory(equalitySteps(50, {{3, 3, 0}, {6, 4, 2}, {6, 5, 1}, {12, 8, 4}, {50, 30, 10}}, 100, 6)),
                     "50-variable equality stack");
}

TEST(NoAllocation, WarmStartedSolvesWithLevelWarmStartOff) {
  SolverOptions o;
  o.level_warm_start = false;
  expectNoAllocation(countAlongTrajectory(humanoidSteps(80, 7), o), "humanoid, level_warm_start off");
}

TEST(NoAllocation, WarmStartedSolvesWithDamping) {
  // Damping (off by default) goes through the damped solve of every soft block.
  SolverOptions o;
  o.damping = 0.1;
  expectNoAllocation(countAlongTrajectory(humanoidSteps(80, 11), o), "humanoid, damping 0.1");
}

TEST(NoAllocation, LargeLevelsSolvedColdAndWarm) {
  // 100 variables and a last level of 100 dense rows: its block is reduced with
  // the matrix products and panels of the large-block code (block_reflector.hpp,
  // factorize), in every cold solve and in warm-started solves that search.
  hqp::test::RandomTrajectoryOptions t;
  t.problem.n = 100;
  t.problem.bounds_level_vars = 25;
  t.problem.levels = {{20, 20, 0, 1.0}, {6, 4, 2, 0.0}, {100, 92, 8, 0.0}};
  t.problem.activity = 0.3;
  t.problem.conflict_noise = 0.2;
  t.steps = 25;
  t.drift = 0.3;
  const std::vector<Problem> steps = hqp::test::randomTrajectory(t, std::uint32_t{12});
  const CountReport warm = countAlongTrajectory(steps);
  EXPECT_GT(warm.active_inequalities_max, 0);
  expectNoAllocation(warm, "100 variables, warm-started");
  SolverOptions cold;
  cold.time_warm_start = false;
  expectNoAllocation(countAlongTrajectory(steps, cold), "100 variables, cold");
}

TEST(NoAllocation, RepeatedSolveOfTheSameProblem) {
  const std::vector<Problem> steps = humanoidSteps(2, 9);
  std::vector<Problem> same(50, steps[1]);
  same[0] = steps[0];
  expectNoAllocation(countAlongTrajectory(same), "same problem repeated");
}

/// steps[s] with the last drop[s] rows of level `level` removed (stable row_ids).
std::vector<Problem> withVaryingRows(std::vector<Problem> steps, int level, int max_drop) {
  for (std::size_t s = 0; s < steps.size(); ++s) {
    Level& L = steps[s].levels[static_cast<std::size_t>(level)];
    const int m = L.rows();
    // 0 on the sizing step, then a pattern that goes up and down (rows coming
    // into range and leaving it, several at a time).
    const int drop = s == 0 ? 0 : static_cast<int>((s * 5) % static_cast<std::size_t>(max_drop + 1));
    L.row_ids.resize(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) L.row_ids[static_cast<std::size_t>(i)] = i;
    L.A.conservativeResize(m - drop, Eigen::NoChange);
    L.lb.conservativeResize(m - drop);
    L.ub.conservativeResize(m - drop);
    L.row_ids.resize(static_cast<std::size_t>(m - drop));
  }
  return steps;
}

/// The allocations a solve must make when the row counts change: Result's
/// per-level vectors whose size changed (w[k]: level k's rows, lambda[k]: the
/// rows of levels 0..k, sized with compute_multipliers off too) are Eigen
/// vectors, reallocated by a resize.
long resultVectorsResized(const Problem& before, const Problem& now) {
  long n = 0;
  int offset_before = 0, offset_now = 0;
  for (std::size_t k = 0; k < now.levels.size(); ++k) {
    offset_before += before.levels[k].rows();
    offset_now += now.levels[k].rows();
    n += before.levels[k].rows() != now.levels[k].rows();
    n += offset_before != offset_now;
  }
  return n;
}

void expectOnlyResultVectorsResized(const std::vector<Problem>& steps, const SolverOptions& options,
                                    const std::string& what) {
  HcodSolver solver(options);
  ASSERT_EQ(solver.solve(steps[0]).status, Status::Optimal) << what;  // sizing: the largest layout
  int changes = 0;
  for (std::size_t s = 1; s < steps.size(); ++s) {
    const long expected = resultVectorsResized(steps[s - 1], steps[s]);
    changes += expected > 0;
    AllocationCounter counter;
    const Result& r = solver.solve(steps[s]);
    const long counted = counter.stop();
    ASSERT_EQ(r.status, Status::Optimal) << what << " step " << s;
    EXPECT_EQ(counted, expected) << what << " step " << s << ": " << counted << " allocations, " << expected
                                 << " result vectors resized\n"
                                 << (counted > 0 ? firstAllocationTrace() : std::string());
    // The reused buffers give the answer of a solver that never saw another layout.
    HcodSolver fresh(options);
    const Result& f = fresh.solve(steps[s]);
    ASSERT_EQ(f.status, Status::Optimal);
    for (std::size_t k = 0; k < f.w.size(); ++k)
      ASSERT_LE((r.w[k] - f.w[k]).cwiseAbs().maxCoeff(), 1e-7 * (1 + f.w[k].cwiseAbs().maxCoeff()))
          << what << " step " << s << " level " << k;
  }
  EXPECT_GT(changes, static_cast<int>(steps.size()) / 2) << what << ": the row counts must change";
}

TEST(NoAllocation, RowsComingAndGoingAllocateOnlyTheResultVectors) {
  // Collision-like rows (level 0 of humanoidSteps) come into range and leave it: once the
  // largest layout has been solved, the buffers are reused (no allocation in the solver);
  // only Result's vectors of the levels whose size changed are reallocated.
  const std::vector<Problem> steps = withVaryingRows(humanoidSteps(80, 21), 0, 12);
  SolverOptions no_multipliers;
  no_multipliers.compute_multipliers = false;
  expectOnlyResultVectorsResized(steps, no_multipliers, "humanoid, compute_multipliers off");
  expectOnlyResultVectorsResized(steps, SolverOptions{}, "humanoid, compute_multipliers on");
  // The equality-only path's buffers too (a task whose row count changes).
  const std::vector<Problem> eq =
      withVaryingRows(equalitySteps(36, {{6, 6, 0}, {12, 10, 2}, {6, 6, 0}, {36, 30, 6}}, 60, 4), 1, 6);
  expectOnlyResultVectorsResized(eq, SolverOptions{}, "equality-only stack");
}

}  // namespace
}  // namespace hqp::test
