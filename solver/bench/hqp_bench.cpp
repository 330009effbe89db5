// hqp-bench: timings of the HCOD solver and the baselines on the cases of
// issue 2 ("Benchmark"), on one pinned core, with every HCOD result checked
// against the cascade before anything is timed. See --help.
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "cases.hpp"
#include "hqp/baselines.hpp"
#include "hqp/hcod_solver.hpp"
#include "hqp/hlsp_json.hpp"
#include "machine_reference.hpp"

namespace {

using hqp::Problem;
using hqp::Result;
using hqp::Status;
using hqp::bench::BenchCase;
using Clock = std::chrono::steady_clock;

const char* kUsage = R"(usage: hqp-bench [options]

Times the HCOD solver and the baselines on the benchmark cases of issue 2, on
one core pinned with sched_setaffinity, and prints median and p99 per case
and method, then one line per target of the issue (PASS/MISS), and with the 36x6
stack a machine reference: Eigen's HouseholderQR and PartialPivLU of the same
stacked 36 x 36 matrix, timed in this binary (what the processor gives). Then
the same stack's ratios timed interleaved (one HCOD solve, one QR, one LU and,
with the svd method, one SVD recursion per round; medians of the per-round
ratios): this machine's speed swings up to 1.7x for seconds at a time, which a
ratio of medians timed one after the other takes in, and an interleaved one not.

Before anything is timed, every HCOD configuration is run on every problem and
must return status optimal with violation vectors equal to the cascade's,
level by level, within 1e-6 (1 + max(|lb_i|, |ub_i|)) per row (the spec's rule).
Otherwise MISMATCH is printed and the bench exits 1 without timing.

Methods (columns "method"):
  hcod-cold      HcodSolver, time_warm_start = false (level-to-level warm start on)
  hcod-l2l       the same configuration, timed separately (paper Fig. 1's middle bar;
                 the difference between the two rows shows the noise of the run)
  hcod-scratch   level_warm_start = false, time_warm_start = false (Fig. 1 "from scratch")
  hcod-warm      time_warm_start = true: one solver instance solves the steps of the
                 trajectory in order, reset() between passes (a single-problem case
                 is re-solved with the previous solve's active set)
  hcod-warm-loop the same, each step first written (untimed) into one Problem reused
                 across steps, as a control loop writes its problem every cycle: the
                 matrices are in cache (hcod-warm reads each stored step from memory)
  svd, cod       SVD / COD recursion (equality-only cases; n/a otherwise)
  cascade        the dense cascade solved from scratch at each level

Options:
  --cpu K          pin to CPU K (default: the last CPU this process may run on)
  --repeat N       timed solves per problem: N solves of a single-problem case,
                   N passes over a trajectory (default 2000 / 10)
  --max-seconds S  stop a (case, method) measurement after S seconds of solving,
                   keeping at least 10 solves / 1 pass (default 3)
  --filter LIST    only the cases whose name contains one of the comma-separated words
                   (a word =NAME matches NAME exactly, e.g. --filter =scale-20)
  --methods LIST   only the methods whose name contains one of the comma-separated words
  --file F.jsonl   also bench the problems of F (repeatable); a file with several
                   problems is treated as a trajectory (in file order)
  --no-builtin     only the --file cases
  --steps N        steps of the built-in trajectories (default 300)
  --multipliers    HCOD with compute_multipliers = true (default false, as in the control loop)
  --no-multipliers HCOD with compute_multipliers = false (the default)
  --time-breakdown HCOD with time_breakdown = true: the JSON rows' decomposition, warm start and
                   active search medians (Result::timings' split; the clock is then read around
                   every update, which the timed solves include). Off (the default), they read 0
  --keep-going     time even after a MISMATCH (exit status is still 1)
  --skip-verify    no verification pass (for profiling the timed loop only; prints UNVERIFIED)
  --stages         after the table, the HCOD rows' mean iterations per stage (each level's,
                   the minimum-norm stage's) and of the time warm start's replay
                   (Result::stage_iterations): where a case's iterations go
  --json           print one JSON object (cases, rows, targets) instead of the table
  --help           this text
)";

struct Config {
  int cpu = -1;
  int repeat = 0;  // 0: default per case kind
  double max_seconds = 3.0;
  std::vector<std::string> filters, method_filters, files;
  bool builtin = true;
  int steps = 300;
  bool multipliers = false;  // the control loop does not need them; --multipliers turns them on
  bool time_breakdown = false;
  bool keep_going = false;
  bool verify = true;
  bool json = false;
  bool stages = false;
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

bool matchesAny(const std::string& name, const std::vector<std::string>& words) {
  if (words.empty()) return true;
  for (const auto& w : words) {
    if (w[0] == '=' ? name == w.substr(1) : name.find(w) != std::string::npos) return true;
  }
  return false;
}

// ---------------------------------------------------------------- methods

enum class Kind { HcodCold, HcodL2L, HcodScratch, HcodWarm, HcodWarmLoop, Svd, Cod, Cascade };
struct Method {
  const char* name;
  Kind kind;
};
const Method kMethods[] = {{"hcod-cold", Kind::HcodCold},       {"hcod-l2l", Kind::HcodL2L},
                           {"hcod-scratch", Kind::HcodScratch}, {"hcod-warm", Kind::HcodWarm},
                           {"hcod-warm-loop", Kind::HcodWarmLoop},
                           {"svd", Kind::Svd},                  {"cod", Kind::Cod},
                           {"cascade", Kind::Cascade}};

bool isTimeWarm(Kind k) { return k == Kind::HcodWarm || k == Kind::HcodWarmLoop; }
bool isHcod(Kind k) { return k == Kind::HcodCold || k == Kind::HcodL2L || k == Kind::HcodScratch || isTimeWarm(k); }

std::unique_ptr<hqp::HlspSolver> makeSolver(Kind kind, const Config& cfg) {
  hqp::SolverOptions o;
  o.compute_multipliers = cfg.multipliers;
  o.time_breakdown = cfg.time_breakdown;
  switch (kind) {
    case Kind::HcodCold:
    case Kind::HcodL2L:
      o.time_warm_start = false;
      o.level_warm_start = true;
      return std::make_unique<hqp::HcodSolver>(o);
    case Kind::HcodScratch:
      o.time_warm_start = false;
      o.level_warm_start = false;
      return std::make_unique<hqp::HcodSolver>(o);
    case Kind::HcodWarm:
    case Kind::HcodWarmLoop:
      o.time_warm_start = true;
      o.level_warm_start = true;
      return std::make_unique<hqp::HcodSolver>(o);
    case Kind::Svd: return std::make_unique<hqp::SvdRecursionSolver>(o);
    case Kind::Cod: return std::make_unique<hqp::CodRecursionSolver>(o);
    case Kind::Cascade: return std::make_unique<hqp::CascadeSolver>(o);
  }
  return nullptr;
}

bool equalityOnly(const BenchCase& c) {
  for (const Problem& p : c.problems)
    for (const auto& L : p.levels)
      for (int i = 0; i < L.rows(); ++i)
        if (!L.isEquality(i)) return false;
  return true;
}

bool applicable(Kind k, const BenchCase& c) { return !((k == Kind::Svd || k == Kind::Cod) && !equalityOnly(c)); }

// ---------------------------------------------------------------- verification

/// v_i = max(lb - a u, 0, a u - ub), computed here from u (the solver's own w is not trusted).
std::vector<Eigen::VectorXd> violations(const Problem& p, const Eigen::VectorXd& u) {
  std::vector<Eigen::VectorXd> v;
  for (const auto& L : p.levels) {
    Eigen::VectorXd Au = L.A * u;
    Eigen::VectorXd vk(L.rows());
    for (int i = 0; i < L.rows(); ++i) vk[i] = std::max({L.lb[i] - Au[i], 0.0, Au[i] - L.ub[i]});
    v.push_back(vk);
  }
  return v;
}

/// Largest |v_a - v_b| / (1e-6 (1 + max finite |bound|)) over every row: <= 1 means agreement.
double disagreement(const Problem& p, const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b,
                    int* worst_level = nullptr, int* worst_row = nullptr) {
  double worst = 0;
  for (std::size_t k = 0; k < p.levels.size(); ++k) {
    const auto& L = p.levels[k];
    for (int i = 0; i < L.rows(); ++i) {
      double scale = 0;
      if (std::isfinite(L.lb[i])) scale = std::max(scale, std::abs(L.lb[i]));
      if (std::isfinite(L.ub[i])) scale = std::max(scale, std::abs(L.ub[i]));
      const double r = std::abs(a[k][i] - b[k][i]) / (1e-6 * (1 + scale));
      if (!(r <= worst)) {  // NaN counts as the worst
        worst = std::isnan(r) ? INFINITY : r;
        if (worst_level) *worst_level = static_cast<int>(k);
        if (worst_row) *worst_row = i;
      }
    }
  }
  return worst;
}

struct CaseFacts {  // what the verification pass learned about a case (HCOD cold results)
  std::vector<std::vector<int>> active_ineq;  // [level] -> per problem, active inequality rows
  std::vector<int> conflicting;               // [level] -> problems with a violated row (v > 1e-9)
  int checked = 0;
  int mismatches = 0;
  std::string baseline_notes;  // svd/cod disagreements (not fatal)
};

CaseFacts verifyCase(const BenchCase& c, const Config& cfg) {
  CaseFacts facts;
  const std::size_t L = c.problems.front().levels.size();
  facts.active_ineq.assign(L, {});
  facts.conflicting.assign(L, 0);

  std::vector<std::vector<Eigen::VectorXd>> ref;
  {
    hqp::CascadeSolver cascade;
    for (const Problem& p : c.problems) {
      const Result& r = cascade.solve(p);
      if (r.status != Status::Optimal) {
        std::fprintf(stderr, "MISMATCH: case %s problem %s: the cascade (reference) returned %s: %s\n",
                     c.name.c_str(), p.name.c_str(), hqp::toString(r.status), r.message.c_str());
        ++facts.mismatches;
      }
      ref.push_back(violations(p, r.u));
    }
  }

  auto check = [&](const char* method, const Problem& p, std::size_t i, const Result& r, bool fatal) -> bool {
    ++facts.checked;
    int lev = -1, row = -1;
    const double d = r.status == Status::Optimal ? disagreement(p, violations(p, r.u), ref[i], &lev, &row) : INFINITY;
    if (r.status == Status::Optimal && d <= 1.0) return true;
    char line[512];
    if (r.status != Status::Optimal)
      std::snprintf(line, sizeof line, "case %s problem %s method %s: status %s (%s)", c.name.c_str(),
                    p.name.c_str(), method, hqp::toString(r.status), r.message.c_str());
    else
      std::snprintf(line, sizeof line,
                    "case %s problem %s method %s: violation differs from the cascade at level %d row %d "
                    "by %.3g x tolerance",
                    c.name.c_str(), p.name.c_str(), method, lev, row, d);
    if (fatal) {
      std::fprintf(stderr, "MISMATCH: %s\n", line);
      ++facts.mismatches;
    } else {
      facts.baseline_notes += std::string("  note: ") + line + "\n";
    }
    return false;
  };

  for (const Method& m : kMethods) {
    if (m.kind == Kind::Cascade || m.kind == Kind::HcodL2L || !applicable(m.kind, c)) continue;
    auto solver = makeSolver(m.kind, cfg);
    const bool fatal = isHcod(m.kind);
    const int passes = isTimeWarm(m.kind) ? 2 : 1;  // the second pass checks reset()
    for (int pass = 0; pass < passes; ++pass) {
      solver->reset();
      for (std::size_t i = 0; i < c.problems.size(); ++i) {
        if (!isTimeWarm(m.kind)) solver->reset();
        const Problem& p = c.problems[i];
        const Result& r = solver->solve(p);
        check(m.name, p, i, r, fatal);
        if (isTimeWarm(m.kind) && c.problems.size() == 1) check(m.name, p, i, solver->solve(p), fatal);
        if (m.kind == Kind::HcodCold && r.status == Status::Optimal) {
          const auto v = violations(p, r.u);
          for (std::size_t k = 0; k < L && k < p.levels.size(); ++k) {
            int n_ineq = 0;
            for (const auto& a : r.active[k])
              if (!p.levels[k].isEquality(a.row)) ++n_ineq;
            facts.active_ineq[k].push_back(n_ineq);
            if (v[k].size() > 0 && v[k].maxCoeff() > 1e-9) ++facts.conflicting[k];
          }
        }
      }
    }
  }
  return facts;
}

// ---------------------------------------------------------------- timing

struct Measurement {
  std::string case_name, method;
  bool applicable = true;
  std::vector<double> wall_us;    // steady_clock around solve()
  std::vector<double> solver_us;  // Result::timings.total_us
  std::vector<double> clean_us;   // wall_us of the solves not preempted (no involuntary context switch)
  std::vector<double> decomposition_us, warm_start_us, active_search_us;  // Result::timings split (HCOD)
  double iterations_mean = 0;
  int iterations_max = 0;
  std::vector<double> stage_iterations_mean;  // Result::stage_iterations, mean per solve (HCOD)
  double replay_iterations_mean = 0;          // iterations outside the stages: the replay
  std::vector<std::string> stage_names;       // the first problem's level names, then "min-norm"
  int non_optimal = 0;
  double median = NAN, p99 = NAN, solver_median = NAN, min = NAN;
  double clean_median = NAN, clean_p99 = NAN;
  std::size_t preempted = 0;
  long allocations = 0;  // heap allocations inside the timed solves (all of them)
};

/// Involuntary context switches of this thread so far: a solve during which it
/// changes was preempted by another process (the machine is shared).
long involuntarySwitches() {
  rusage ru;
  getrusage(RUSAGE_THREAD, &ru);
  return ru.ru_nivcsw;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t idx = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(idx, v.size() - 1)];
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Measurement measure(const BenchCase& c, const Method& m, const Config& cfg) {
  Measurement out;
  out.case_name = c.name;
  out.method = m.name;
  if (!applicable(m.kind, c)) {
    out.applicable = false;
    return out;
  }
  auto solver = makeSolver(m.kind, cfg);
  const bool warm = isTimeWarm(m.kind);
  // hcod-warm-loop: each step is first written (untimed) into one Problem, as a
  // control loop writes its problem every cycle; its matrices are then in cache,
  // where hcod-warm reads each stored step's from memory.
  const bool rewrite = m.kind == Kind::HcodWarmLoop;
  Problem written = c.problems.front();
  const std::size_t P = c.problems.size();
  const bool traj = P > 1;
  const int repeat = cfg.repeat > 0 ? cfg.repeat : (traj ? 10 : 2000);
  const std::size_t capacity = traj ? static_cast<std::size_t>(repeat) * P : static_cast<std::size_t>(repeat);
  out.wall_us.reserve(capacity);
  out.solver_us.reserve(capacity);
  out.clean_us.reserve(capacity);
  long long iter_sum = 0;

  auto one = [&](const Problem& stored, bool record) {
    if (!warm) solver->reset();
    if (rewrite) written = stored;  // same layout: element-wise copies into the same buffers
    const Problem& p = rewrite ? written : stored;
    const long switches = record ? involuntarySwitches() : 0;  // outside the timed region
    const long allocs = hqp::bench::allocationCount();
    const auto t0 = Clock::now();
    const Result& r = solver->solve(p);
    const auto t1 = Clock::now();
    if (!record) return;
    out.allocations += hqp::bench::allocationCount() - allocs;
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    out.wall_us.push_back(us);
    if (involuntarySwitches() == switches) out.clean_us.push_back(us);
    else ++out.preempted;
    out.solver_us.push_back(r.timings.total_us);
    out.decomposition_us.push_back(r.timings.decomposition_us);
    out.warm_start_us.push_back(r.timings.warm_start_us);
    out.active_search_us.push_back(r.timings.active_search_us);
    iter_sum += r.iterations;
    out.iterations_max = std::max(out.iterations_max, r.iterations);
    if (out.stage_iterations_mean.size() < r.stage_iterations.size())
      out.stage_iterations_mean.resize(r.stage_iterations.size(), 0.0);  // sums until the end
    long in_stages = 0;
    for (std::size_t k = 0; k < r.stage_iterations.size(); ++k) {
      out.stage_iterations_mean[k] += r.stage_iterations[k];
      in_stages += r.stage_iterations[k];
    }
    if (!r.stage_iterations.empty()) out.replay_iterations_mean += static_cast<double>(r.iterations - in_stages);
    if (r.status != Status::Optimal) ++out.non_optimal;
  };

  const double budget_us = cfg.max_seconds * 1e6;
  if (traj) {
    // Warm-up: one pass. Then `repeat` passes, each from a reset solver.
    solver->reset();
    for (const Problem& p : c.problems) one(p, false);
    double spent = 0;
    for (int pass = 0; pass < repeat; ++pass) {
      solver->reset();
      const auto t0 = Clock::now();
      for (const Problem& p : c.problems) one(p, true);
      spent += std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
      if (spent > budget_us) break;
    }
  } else {
    const Problem& p = c.problems.front();
    solver->reset();
    const auto w0 = Clock::now();
    for (int i = 0; i < std::max(20, repeat / 10); ++i) {
      one(p, false);
      if (std::chrono::duration<double>(Clock::now() - w0).count() > 0.2) break;
    }
    const auto t0 = Clock::now();
    for (int i = 0; i < repeat; ++i) {
      one(p, true);
      if (i >= 9 && std::chrono::duration<double, std::micro>(Clock::now() - t0).count() > budget_us)
        break;
    }
  }
  const std::size_t n = out.wall_us.size();
  out.iterations_mean = n ? static_cast<double>(iter_sum) / static_cast<double>(n) : 0;
  for (double& x : out.stage_iterations_mean) x = n ? x / static_cast<double>(n) : 0;
  out.replay_iterations_mean = n ? out.replay_iterations_mean / static_cast<double>(n) : 0;
  for (const hqp::Level& L : c.problems.front().levels) out.stage_names.push_back(L.name.empty() ? "level" : L.name);
  out.stage_names.push_back("min-norm");
  out.median = median(out.wall_us);
  out.p99 = percentile(out.wall_us, 0.99);
  out.min = n ? *std::min_element(out.wall_us.begin(), out.wall_us.end()) : NAN;
  out.solver_median = median(out.solver_us);
  out.clean_median = median(out.clean_us);
  out.clean_p99 = percentile(out.clean_us, 0.99);
  return out;
}

// ---------------------------------------------------------------- targets

struct Target {
  std::string label;
  std::string case_name, method;
  enum What { Median, P99, SvdRatio } what;
  double limit;  // us, or minimal ratio
  double measured = NAN;        // over every timed solve
  double measured_clean = NAN;  // over the solves that were not preempted
  bool available = false;
  bool pass = false, pass_clean = false;
};

std::vector<Target> issueTargets() {
  return {
      {"paper 36x6 equality stack, HCOD median <= 5 us", "paper-36x6", "hcod-cold", Target::Median, 5},
      {"paper 36x6: SVD recursion / HCOD median >= 10x", "paper-36x6", "hcod-cold", Target::SvdRatio, 10},
      {"paper 50 vars (3/6/6/12/50), HCOD median <= 20 us", "paper-50", "hcod-cold", Target::Median, 20},
      {"humanoid cold, median <= 30 us", "humanoid", "hcod-cold", Target::Median, 30},
      {"humanoid time-warm along trajectory, median <= 10 us", "humanoid", "hcod-warm", Target::Median, 10},
      {"humanoid time-warm along trajectory, p99 <= 40 us", "humanoid", "hcod-warm", Target::P99, 40},
      {"collision cold, median <= 45 us", "collision", "hcod-cold", Target::Median, 45},
      {"collision time-warm along trajectory, median <= 11 us", "collision", "hcod-warm", Target::Median, 11},
      {"scale n=100, HCOD median <= 500 us (>= 2x DAQP 1.0 ms)", "scale-100", "hcod-cold", Target::Median, 500},
      {"scale n=200, HCOD median <= 4000 us (>= 2x DAQP 8.3 ms)", "scale-200", "hcod-cold", Target::Median, 4000},
  };
}

const Measurement* find(const std::vector<Measurement>& ms, const std::string& c, const std::string& m) {
  for (const auto& x : ms)
    if (x.case_name == c && x.method == m && x.applicable && !x.wall_us.empty()) return &x;
  return nullptr;
}

void evaluate(std::vector<Target>& targets, const std::vector<Measurement>& ms) {
  for (auto& t : targets) {
    const Measurement* h = find(ms, t.case_name, t.method);
    if (!h) continue;
    if (t.what == Target::SvdRatio) {
      const Measurement* s = find(ms, t.case_name, "svd");
      if (!s) continue;
      t.measured = s->median / h->median;
      t.pass = t.measured >= t.limit;
      t.measured_clean = s->clean_median / h->clean_median;
      t.pass_clean = t.measured_clean >= t.limit;
    } else {
      t.measured = t.what == Target::Median ? h->median : h->p99;
      t.pass = t.measured <= t.limit && h->non_optimal == 0;
      t.measured_clean = t.what == Target::Median ? h->clean_median : h->clean_p99;
      t.pass_clean = t.measured_clean <= t.limit && h->non_optimal == 0;
    }
    t.available = true;
  }
}

// ---------------------------------------------------------------- output

/// The processor as /proc/cpuinfo names it, with its family and model (a virtual machine's
/// "model name" may be only the vendor's line, e.g. "AMD EPYC", for processors whose speed
/// differs by 2x) and the widest vector instructions this binary was compiled for: the
/// figures of one run are comparable only with runs on the same processor and build.
std::string cpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line, name = "unknown", family, model;
  auto value = [&](const std::string& l) {
    const auto pos = l.find(':');
    return pos == std::string::npos || pos + 2 > l.size() ? std::string() : l.substr(pos + 2);
  };
  while (std::getline(f, line) && line.find_first_not_of(" \t") != std::string::npos) {
    if (line.rfind("model name", 0) == 0) name = value(line);
    else if (line.rfind("cpu family", 0) == 0) family = value(line);
    else if (line.rfind("model", 0) == 0 && line.rfind("model name", 0) != 0) model = value(line);
  }
  if (!family.empty()) name += ", family " + family + " model " + model;
#if defined(__AVX512F__)
  name += ", AVX-512";
#elif defined(__AVX2__)
  name += ", AVX2";
#elif defined(__AVX__)
  name += ", AVX";
#else
  name += ", SSE2";
#endif
  return name;
}

std::string jsonEscape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\', o += ch;
    else if (static_cast<unsigned char>(ch) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", ch);
      o += b;
    } else o += ch;
  }
  return o;
}

std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

std::string activeSummary(const std::vector<int>& v) {
  if (v.empty()) return "-";
  std::vector<int> s = v;
  std::sort(s.begin(), s.end());
  if (s.back() == 0) return "";
  char b[64];
  std::snprintf(b, sizeof b, "%d/%d/%d/%d", s.front(), s[s.size() / 2], s[(s.size() * 9) / 10], s.back());
  return b;
}

int lastAllowedCpu() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)) - 1;
  for (int c = CPU_SETSIZE - 1; c >= 0; --c)
    if (CPU_ISSET(c, &set)) return c;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Config cfg;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    // Whole-string numbers ("5x" is refused, not read as 5); std::sto* throw on the rest.
    auto wholeInt = [](const std::string& t) {
      size_t used = 0;
      const int v = std::stoi(t, &used);
      if (used != t.size()) throw std::invalid_argument(t);
      return v;
    };
    auto wholeDouble = [](const std::string& t) {
      size_t used = 0;
      const double v = std::stod(t, &used);
      if (used != t.size() || !std::isfinite(v)) throw std::invalid_argument(t);
      return v;
    };
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "hqp-bench: %s needs a value (see --help)\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (a == "--help" || a == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (a == "--cpu") cfg.cpu = wholeInt(value());
      else if (a == "--repeat") cfg.repeat = wholeInt(value());
      else if (a == "--max-seconds") cfg.max_seconds = wholeDouble(value());
      else if (a == "--filter") cfg.filters = splitList(value());
      else if (a == "--methods") cfg.method_filters = splitList(value());
      else if (a == "--file") cfg.files.push_back(value());
      else if (a == "--no-builtin") cfg.builtin = false;
      else if (a == "--steps") cfg.steps = wholeInt(value());
      else if (a == "--no-multipliers") cfg.multipliers = false;
      else if (a == "--multipliers") cfg.multipliers = true;
      else if (a == "--time-breakdown") cfg.time_breakdown = true;
      else if (a == "--keep-going") cfg.keep_going = true;
      else if (a == "--skip-verify") cfg.verify = false;
      else if (a == "--json") cfg.json = true;
      else if (a == "--stages") cfg.stages = true;
      else {
        std::fprintf(stderr, "hqp-bench: unknown option %s (see --help)\n", a.c_str());
        return 2;
      }
    } catch (const std::exception&) {
      std::fprintf(stderr, "hqp-bench: bad value for %s: '%s' (see --help)\n", a.c_str(), argv[i]);
      return 2;
    }
  }
  if (cfg.repeat < 0 || cfg.steps < 2 || cfg.max_seconds <= 0) {
    std::fprintf(stderr, "hqp-bench: --repeat >= 1, --steps >= 2, --max-seconds > 0\n");
    return 2;
  }

  // Pin to one core.
  if (cfg.cpu < 0) cfg.cpu = lastAllowedCpu();
  {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cfg.cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      std::fprintf(stderr, "hqp-bench: cannot pin to CPU %d\n", cfg.cpu);
      return 2;
    }
  }

  // Cases.
  std::vector<BenchCase> cases;
  if (cfg.builtin)
    for (auto& c : hqp::bench::builtinCases(cfg.steps))
      if (matchesAny(c.name, cfg.filters)) cases.push_back(std::move(c));
  for (const std::string& path : cfg.files) {
    std::vector<hqp::ProblemEntry> entries;
    std::string err;
    if (!hqp::readProblemFile(path, entries, err)) {
      std::fprintf(stderr, "hqp-bench: %s\n", err.c_str());
      return 2;
    }
    BenchCase c;
    c.name = path.substr(path.find_last_of('/') + 1);
    if (c.name.size() > 6 && c.name.compare(c.name.size() - 6, 6, ".jsonl") == 0) c.name.resize(c.name.size() - 6);
    for (auto& e : entries) {
      if (e.ok()) c.problems.push_back(std::move(e.problem));
      else std::fprintf(stderr, "hqp-bench: %s: %s skipped: %s\n", path.c_str(), e.name.c_str(), e.error->message.c_str());
    }
    if (c.problems.empty()) {
      std::fprintf(stderr, "hqp-bench: %s: no valid problem\n", path.c_str());
      return 2;
    }
    c.trajectory = c.problems.size() > 1;
    c.description = std::to_string(c.problems.size()) + " problem(s) from " + path;
    if (matchesAny(c.name, cfg.filters)) cases.push_back(std::move(c));
  }
  if (cases.empty()) {
    std::fprintf(stderr, "hqp-bench: no case selected\n");
    return 2;
  }

  FILE* info = cfg.json ? stderr : stdout;
  std::fprintf(info, "hqp-bench: pinned to CPU %d (%s), %s%s%s\n", cfg.cpu, cpuModel().c_str(),
#ifdef NDEBUG
               "NDEBUG",
#else
               "ASSERTIONS ON (not a release build)",
#endif
               cfg.multipliers ? "" : ", compute_multipliers=false", cfg.time_breakdown ? ", time_breakdown=true" : "");

  // Verification before any timing.
  std::vector<CaseFacts> facts;
  int mismatches = 0;
  for (const auto& c : cases) {
    facts.push_back(cfg.verify ? verifyCase(c, cfg) : CaseFacts{});
    mismatches += facts.back().mismatches;
  }
  if (!cfg.verify) std::fprintf(info, "UNVERIFIED: --skip-verify given, results are not checked against the cascade\n");
  if (!cfg.json && cfg.verify) {
    std::printf("\nCases (verification: HCOD vs cascade, every problem; active inequality rows per level "
                "min/median/p90/max over problems, levels with a violated row: problems)\n");
    for (std::size_t ci = 0; ci < cases.size(); ++ci) {
      const auto& c = cases[ci];
      const auto& f = facts[ci];
      std::printf("  %-12s %s\n", c.name.c_str(), c.description.c_str());
      std::string act, conf;
      const Problem& p0 = c.problems.front();
      for (std::size_t k = 0; k < f.active_ineq.size(); ++k) {
        const std::string s = activeSummary(f.active_ineq[k]);
        const std::string lname = p0.levels[k].name.empty() ? "L" + std::to_string(k) : p0.levels[k].name;
        if (!s.empty()) act += " " + lname + "=" + s;
        if (f.conflicting[k] > 0) conf += " " + lname + "=" + std::to_string(f.conflicting[k]) + "/" + std::to_string(c.problems.size());
      }
      std::printf("               active:%s | conflicts:%s | %d results checked, %s\n", act.empty() ? " none" : act.c_str(),
                  conf.empty() ? " none" : conf.c_str(), f.checked, f.mismatches ? "MISMATCH" : "all agree");
      if (!f.baseline_notes.empty()) std::fputs(f.baseline_notes.c_str(), stdout);
    }
  }
  if (mismatches > 0) {
    std::fprintf(stderr, "\n*** MISMATCH: %d HCOD result(s) not optimal or not equal to the cascade ***\n", mismatches);
    if (!cfg.keep_going) return 1;
  }

  // Timing.
  std::vector<Measurement> ms;
  for (const auto& c : cases)
    for (const Method& m : kMethods)
      if (matchesAny(m.name, cfg.method_filters)) ms.push_back(measure(c, m, cfg));

  std::vector<Target> targets = issueTargets();
  evaluate(targets, ms);

  if (cfg.json) {
    std::string o = "{\"cpu\":" + std::to_string(cfg.cpu) + ",\"cpu_model\":\"" + jsonEscape(cpuModel()) +
                    "\",\"mismatches\":" + std::to_string(mismatches) + ",\"cases\":[";
    for (std::size_t ci = 0; ci < cases.size(); ++ci) {
      if (ci) o += ",";
      o += "{\"name\":\"" + jsonEscape(cases[ci].name) + "\",\"description\":\"" + jsonEscape(cases[ci].description) +
           "\",\"problems\":" + std::to_string(cases[ci].problems.size()) + ",\"n\":" +
           std::to_string(cases[ci].problems.front().n) + "}";
    }
    o += "],\"results\":[";
    bool first = true;
    for (const auto& m : ms) {
      if (!first) o += ",";
      first = false;
      o += "{\"case\":\"" + jsonEscape(m.case_name) + "\",\"method\":\"" + m.method + "\"";
      if (!m.applicable) {
        o += ",\"applicable\":false}";
        continue;
      }
      o += ",\"applicable\":true,\"samples\":" + std::to_string(m.wall_us.size()) + ",\"median_us\":" + num(m.median) +
           ",\"p99_us\":" + num(m.p99) + ",\"min_us\":" + num(m.min) + ",\"solver_median_us\":" + num(m.solver_median) +
           ",\"clean_median_us\":" + num(m.clean_median) + ",\"clean_p99_us\":" + num(m.clean_p99) +
           ",\"preempted\":" + std::to_string(m.preempted) + ",\"decomposition_median_us\":" +
           num(median(m.decomposition_us)) + ",\"warm_start_median_us\":" + num(median(m.warm_start_us)) +
           ",\"active_search_median_us\":" + num(median(m.active_search_us)) + ",\"allocations_per_solve\":" +
           num(static_cast<double>(m.allocations) / static_cast<double>(m.wall_us.size())) +
           ",\"iterations_mean\":" + num(m.iterations_mean) + ",\"iterations_max\":" + std::to_string(m.iterations_max) +
           ",\"non_optimal\":" + std::to_string(m.non_optimal);
      if (!m.stage_iterations_mean.empty()) {
        o += ",\"stage_iterations_mean\":[";
        for (std::size_t k = 0; k < m.stage_iterations_mean.size(); ++k)
          o += (k ? "," : "") + num(m.stage_iterations_mean[k]);
        o += "],\"replay_iterations_mean\":" + num(m.replay_iterations_mean);
      }
      o += "}";
    }
    o += "],\"targets\":[";
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const auto& t = targets[i];
      if (i) o += ",";
      o += "{\"target\":\"" + jsonEscape(t.label) + "\",\"case\":\"" + t.case_name + "\",\"limit\":" + num(t.limit) +
           ",\"measured\":" + num(t.measured) + ",\"result\":\"" + (t.available ? (t.pass ? "PASS" : "MISS") : "n/a") +
           "\",\"measured_clean\":" + num(t.measured_clean) + ",\"result_clean\":\"" +
           (t.available ? (t.pass_clean ? "PASS" : "MISS") : "n/a") + "\"}";
    }
    o += "]}\n";
    std::fputs(o.c_str(), stdout);
  } else {
    const std::string rule(129, '-');
    std::printf("\n%-12s | %-14s | %10s | %10s | %10s | %10s | %10s | %6s | %7s | %6s | %7s | %s\n", "case", "method",
                "median us", "p99 us", "min us", "clean med", "clean p99", "preem", "iters", "allocs", "samples",
                "status");
    std::printf("%s\n", rule.c_str());
    std::string last_case;
    for (const auto& m : ms) {
      if (!last_case.empty() && m.case_name != last_case) std::printf("%s\n", rule.c_str());
      last_case = m.case_name;
      if (!m.applicable) {
        std::printf("%-12s | %-14s | %10s | %10s | %10s | %10s | %10s | %6s | %7s | %6s | %7s | %s\n",
                    m.case_name.c_str(), m.method.c_str(), "n/a", "n/a", "n/a", "n/a", "n/a", "-", "n/a", "-", "-",
                    "has inequalities");
        continue;
      }
      std::string status = m.non_optimal ? std::to_string(m.non_optimal) + " NOT OPTIMAL" : "optimal";
      const double preempt_pct = 100.0 * static_cast<double>(m.preempted) / static_cast<double>(m.wall_us.size());
      const double allocs = static_cast<double>(m.allocations) / static_cast<double>(m.wall_us.size());
      auto cell = [](double x) {
        char b[32];
        if (std::isfinite(x)) std::snprintf(b, sizeof b, "%.2f", x);
        else std::snprintf(b, sizeof b, "-");
        return std::string(b);
      };
      std::printf("%-12s | %-14s | %10.2f | %10.2f | %10.2f | %10s | %10s | %5.1f%% | %7.2f | %6.1f | %7zu | %s\n",
                  m.case_name.c_str(), m.method.c_str(), m.median, m.p99, m.min, cell(m.clean_median).c_str(),
                  cell(m.clean_p99).c_str(),
                  preempt_pct, m.iterations_mean, allocs, m.wall_us.size(), status.c_str());
    }
    if (cfg.stages) {
      std::printf("\nMean iterations per solve, by stage (Result::stage_iterations; replay: the time warm start's):\n");
      for (const auto& m : ms) {
        if (!m.applicable || m.stage_iterations_mean.empty()) continue;
        std::printf("  %-12s %-14s", m.case_name.c_str(), m.method.c_str());
        for (std::size_t k = 0; k < m.stage_iterations_mean.size(); ++k)
          std::printf(" | %s %.2f", k < m.stage_names.size() ? m.stage_names[k].c_str() : "?", m.stage_iterations_mean[k]);
        std::printf(" | replay %.2f\n", m.replay_iterations_mean);
      }
    }
    std::printf("\n(median/p99/min: every timed solve, steady_clock around solve(); clean: the solves without an\n"
                " involuntary context switch; preem: share of solves preempted; iters: mean active-set iterations\n"
                " per solve, 0 on the equality-only fast path; allocs: heap allocations per solve, mean)\n");
    std::printf("\nTargets (issue 2):\n");
    for (const auto& t : targets) {
      if (!t.available) {
        std::printf("  %-58s n/a (case or method not run)\n", t.label.c_str());
        continue;
      }
      if (t.what == Target::SvdRatio)
        std::printf("  %-58s measured %8.1fx  %s   | clean %8.1fx  %s\n", t.label.c_str(), t.measured,
                    t.pass ? "PASS" : "MISS", t.measured_clean, t.pass_clean ? "PASS" : "MISS");
      else
        std::printf("  %-58s measured %9.2f us  %s %-9s| clean %s\n", t.label.c_str(), t.measured,
                    t.pass ? "PASS" : "MISS", t.pass ? "" : ("(" + num(t.measured / t.limit) + "x)").c_str(),
                    !std::isfinite(t.measured_clean)
                        ? "-  (every solve was preempted)"
                        : (num(t.measured_clean) + " us  " + (t.pass_clean ? "PASS" : "MISS") +
                           (t.pass_clean ? "" : " (" + num(t.measured_clean / t.limit) + "x)"))
                              .c_str());
    }
    for (const char* name : {"humanoid", "collision"})
      if (const Measurement* loop = find(ms, name, "hcod-warm-loop"))
        std::printf("\n%s time-warm, problem written each cycle (hcod-warm-loop): median %.2f us, p99 %.2f us "
                    "(not a target line: the targets time the stored steps, hcod-warm)",
                    name, loop->median, loop->p99);
    std::printf("\n");
    if (const Measurement* h = find(ms, "paper-36x6", "hcod-cold"))
      if (const Measurement* s = find(ms, "paper-36x6", "svd"))
        std::printf("\nSVD/HCOD speed-up on the 36x6 stack: %.1fx (svd %.2f us / hcod-cold %.2f us, medians); "
                    "clean: %.1fx (%.2f / %.2f)\n",
                    s->median / h->median, s->median, h->median, s->clean_median / h->clean_median, s->clean_median,
                    h->clean_median);
    // What the processor gives: Eigen's dense factorisations of the same stacked matrix.
    if (const Measurement* h = find(ms, "paper-36x6", "hcod-cold"))
      for (const auto& c : cases)
        if (c.name == "paper-36x6") {
          const int repeat = cfg.repeat > 0 ? cfg.repeat : 2000;
          const hqp::bench::DenseReference ref = hqp::bench::denseReference(c.problems.front(), repeat, cfg.max_seconds);
          std::printf("\nMachine reference, the 36x6 stack's stacked J (%d x %d), Eigen in this build (medians of %d): "
                      "HouseholderQR of J^T (the LQ the HCOD computes) %.2f us, PartialPivLU of J %.2f us; "
                      "the whole HCOD solve %.2f us (%.2fx the QR's time)\n",
                      ref.rows, ref.cols, ref.samples, ref.householder_qr_us, ref.partial_piv_lu_us, h->median,
                      h->median / ref.householder_qr_us);
          // The same ratios with the calls interleaved, one of each per round, so that a slow
          // phase of the machine falls on all of them (machine_reference.hpp).
          const Problem& p = c.problems.front();
          const bool with_svd = find(ms, "paper-36x6", "svd") != nullptr;
          auto hcod = makeSolver(Kind::HcodCold, cfg);
          auto svd = makeSolver(Kind::Svd, cfg);
          hqp::bench::DenseFactorisations dense(p);
          std::vector<std::function<void()>> calls = {[&] { hcod->reset(); hcod->solve(p); },
                                                      [&] { dense.householderQr(); }, [&] { dense.partialPivLu(); }};
          if (with_svd) calls.push_back([&] { svd->solve(p); });
          const auto t = hqp::bench::interleavedMicroseconds(calls, repeat, 2 * cfg.max_seconds);
          std::printf("Interleaved (HCOD solve, QR, LU%s in turn, %zu rounds; medians of the per-round ratios): "
                      "HCOD / QR %.2fx, HCOD / LU %.2fx",
                      with_svd ? ", SVD recursion" : "", t[0].size(), hqp::bench::medianRatio(t[0], t[1]),
                      hqp::bench::medianRatio(t[0], t[2]));
          if (with_svd) std::printf(", SVD / HCOD %.1fx", hqp::bench::medianRatio(t[3], t[0]));
          std::printf("\n");
        }
  }
  return mismatches > 0 ? 1 : 0;
}
