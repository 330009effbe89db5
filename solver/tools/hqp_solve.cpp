// hqp-solve: solves the problems of an HLSP file and writes one solution line
// per problem (../shared/spec/hlsp-format.md). See usage() for the options and
// exit codes.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "hqp/hlsp_json.hpp"
#include "hqp/solver.hpp"

namespace {

const char* const kUsage = R"(usage: hqp-solve [options] PROBLEM_FILE

Solves every problem of PROBLEM_FILE (one JSON object, or JSON Lines: one
problem per line; "-" reads standard input) and writes one solution line per
problem, in order, in the format hlsp-solution/1.

options:
  --method M      hcod (default), svd, cod or cascade
  --warm-start    time warm start: one solver goes along the file's problems as
                  along a trajectory, each solve starting from the previous one.
                  Without it the solver is reset before every solve (cold).
  --repeat N      solve each problem N times (default 1) and report the median
                  solve_us. With --warm-start the whole file is replayed N times
                  from a reset solver, so every repeat of problem k starts from
                  the state problem k-1 left, as in a controller. The solution
                  written is the one of the first pass.
  --out FILE      write the solutions to FILE (default: standard output)
  --summary       a readable summary on standard error: per problem status,
                  iterations, solve_us, per level rows, active rows, |w|
  --lambda        also write the Lagrange multipliers ("lambda") per level
  --help          this text

Each line has the spec's fields, plus "method" and "active" (per level, the
rows held at a bound as [row, side], side -1 lower, 0 equality, +1 upper).
solve_us is the solver's own measure of the solve alone (Result timings).
w is computed from the written x by the spec's definition.

exit status:
  0  every problem solved with status optimal
  1  usage error (unknown option, bad value, no file) or a file that cannot
     be read or written
  2  at least one problem was invalid (status invalid_input: a refused
     problem, or a line that is not JSON, named "line N"); the others are
     still solved and written
  3  no invalid problem, but at least one solve ended with another status
     than optimal (max_iterations, unsupported, numerical_error)
)";

struct Options {
  std::string method = "hcod";
  bool warm_start = false;
  int repeat = 1;
  std::string out;
  bool summary = false;
  bool lambda = false;
  std::string file;
};

int usageError(const std::string& message) {
  std::cerr << "hqp-solve: " << message << "\n(hqp-solve --help for usage)\n";
  return 1;
}

// Returns -1 when the program should go on, otherwise the exit status.
int parseArguments(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    std::string value;
    bool has_value = false;
    if (arg.rfind("--", 0) == 0 && arg.find('=') != std::string::npos) {
      value = arg.substr(arg.find('=') + 1);
      arg = arg.substr(0, arg.find('='));
      has_value = true;
    }
    auto takeValue = [&]() -> bool {
      if (has_value) return true;
      if (i + 1 >= argc) return false;
      value = argv[++i];
      return true;
    };
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (arg == "--method") {
      if (!takeValue()) return usageError("--method needs a value");
      o.method = value;
    } else if (arg == "--warm-start") {
      o.warm_start = true;
    } else if (arg == "--repeat") {
      if (!takeValue()) return usageError("--repeat needs a value");
      std::size_t used = 0;
      try {
        o.repeat = std::stoi(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != value.size() || o.repeat < 1) return usageError("--repeat needs an integer >= 1, got \"" + value + "\"");
    } else if (arg == "--out") {
      if (!takeValue()) return usageError("--out needs a file name");
      o.out = value;
    } else if (arg == "--summary") {
      o.summary = true;
    } else if (arg == "--lambda") {
      o.lambda = true;
    } else if (arg.size() > 1 && arg[0] == '-') {
      return usageError("unknown option " + std::string(argv[i]));
    } else if (!o.file.empty()) {
      return usageError("one problem file only (got \"" + o.file + "\" and \"" + arg + "\")");
    } else {
      o.file = arg;
    }
  }
  if (o.file.empty()) return usageError("no problem file");
  return -1;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

// The line written for a problem that was solved: never "optimal" unless the
// solver said so and its x has n finite entries.
hqp::Solution solvedLine(const hqp::ProblemEntry& entry, const hqp::Result& result, const std::string& method,
                         double solve_us) {
  hqp::Solution s = hqp::solutionFromResult(entry.name, result, method);
  s.solve_us = solve_us;
  if (result.status == hqp::Status::InvalidInput) s.message = "line " + std::to_string(entry.line) + ": " + s.message;
  const bool x_usable = s.x.size() == entry.problem.n;
  if (result.status == hqp::Status::Optimal && !(x_usable && s.x.allFinite())) {
    s.status = hqp::toString(hqp::Status::NumericalError);
    s.message = "the solver reported optimal but returned x with " + std::to_string(s.x.size()) +
                " entries (n = " + std::to_string(entry.problem.n) + ") or non-finite values";
  }
  // w by the spec's definition from the x written, so the two always agree.
  if (x_usable) {
    hqp::computeSlacks(entry.problem, s.x, s.w);
  } else {
    s.x.resize(0);
    s.w.clear();
  }
  return s;
}

hqp::Solution invalidLine(const hqp::ProblemEntry& entry) {
  hqp::Solution s;
  s.name = entry.name;
  s.status = hqp::toString(hqp::Status::InvalidInput);
  const std::string& m = entry.error->message;
  // Say where in the file; messages about non-JSON text already start with it.
  s.message = m.rfind("line ", 0) == 0 ? m : "line " + std::to_string(entry.line) + ": " + m;
  return s;
}

void printSummary(const Options& o, const std::vector<hqp::ProblemEntry>& entries,
                  const std::vector<hqp::Solution>& lines, const std::vector<hqp::Result>& results) {
  std::FILE* e = stderr;
  std::fprintf(e, "hqp-solve: %s, method %s, %s, repeat %d\n", o.file.c_str(), o.method.c_str(),
               o.warm_start ? "time warm start" : "cold starts", o.repeat);
  int optimal = 0, invalid = 0, other = 0;
  std::vector<double> times;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const hqp::Solution& s = lines[k];
    std::fprintf(e, "  %s: %s", s.name.c_str(), s.status.c_str());
    if (!entries[k].ok()) {
      ++invalid;
      std::fprintf(e, ": %s\n", s.message.c_str());
      continue;
    }
    (s.status == "optimal" ? optimal : other) += 1;
    times.push_back(s.solve_us);
    std::fprintf(e, ", %d iterations, %.2f us", s.iterations, s.solve_us);
    if (s.status != "optimal") std::fprintf(e, " (%s)", s.message.c_str());
    std::fprintf(e, "\n");
    const hqp::Problem& p = entries[k].problem;
    for (std::size_t l = 0; l < p.levels.size(); ++l) {
      std::fprintf(e, "    level %zu \"%s\": %d rows", l, p.levels[l].name.c_str(), p.levels[l].rows());
      if (l < results[k].active.size()) std::fprintf(e, ", %zu active", results[k].active[l].size());
      if (l < s.w.size()) std::fprintf(e, ", |w| = %.3g", s.w[l].norm());
      std::fprintf(e, "\n");
    }
  }
  std::fprintf(e, "%zu problems: %d optimal, %d invalid_input, %d other", entries.size(), optimal, invalid, other);
  if (!times.empty())
    std::fprintf(e, "; solve_us median %.2f, max %.2f", median(times), *std::max_element(times.begin(), times.end()));
  std::fprintf(e, "\n");
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int status = parseArguments(argc, argv, o); status >= 0) return status;

  hqp::SolverOptions solver_options;
  solver_options.time_warm_start = o.warm_start;
  std::unique_ptr<hqp::HlspSolver> solver = hqp::makeSolver(o.method, solver_options);
  if (!solver) return usageError("unknown method \"" + o.method + "\" (hcod, svd, cod or cascade)");

  std::vector<hqp::ProblemEntry> entries;
  if (o.file == "-") {
    entries = hqp::parseProblemText(std::string(std::istreambuf_iterator<char>(std::cin), {}));
  } else if (std::string error; !hqp::readProblemFile(o.file, entries, error)) {
    std::cerr << "hqp-solve: " << error << "\n";
    return 1;
  }
  if (entries.empty()) {
    std::cerr << "hqp-solve: " << o.file << ": no problem in the file\n";
    return 2;
  }

  // Pass-major repeats (see --repeat in the usage): each pass is one run along
  // the file; the first pass's results are written, the timings of all passes
  // give the median.
  std::vector<hqp::Result> results(entries.size());
  std::vector<std::vector<double>> times(entries.size());
  for (int pass = 0; pass < o.repeat; ++pass) {
    if (o.warm_start) solver->reset();
    for (std::size_t k = 0; k < entries.size(); ++k) {
      if (!entries[k].ok()) continue;  // an invalid problem never reaches the solver
      if (!o.warm_start) solver->reset();
      try {
        const hqp::Result& r = solver->solve(entries[k].problem);
        times[k].push_back(r.timings.total_us);
        if (pass == 0) results[k] = r;
      } catch (const std::bad_alloc&) {
        // HcodSolver refuses a workspace it cannot allocate by itself; the
        // baselines allocate as they solve (the cascade's dense QPs). Under a
        // tighter limit than the machine's memory (ulimit -v, a container) the
        // problem is refused and a fresh solver goes on with the others.
        entries[k].error = hqp::ValidationError{
            -1, -1, "n", "field \"n\": out of memory while solving it (n = " + std::to_string(entries[k].problem.n) + ")"};
        solver = hqp::makeSolver(o.method, solver_options);
      }
    }
  }

  std::vector<hqp::Solution> lines;
  bool any_invalid = false, any_other = false;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    if (!entries[k].ok()) {
      lines.push_back(invalidLine(entries[k]));
      any_invalid = true;
    } else {
      lines.push_back(solvedLine(entries[k], results[k], o.method, median(times[k])));
      // A solver may refuse what the reader passed (HcodSolver: a workspace it cannot allocate).
      const std::string& st = lines.back().status;
      any_invalid = any_invalid || st == hqp::toString(hqp::Status::InvalidInput);
      any_other = any_other || (st != "optimal" && st != hqp::toString(hqp::Status::InvalidInput));
    }
  }

  std::ofstream file;
  if (!o.out.empty()) {
    file.open(o.out);
    if (!file) {
      std::cerr << "hqp-solve: cannot write " << o.out << "\n";
      return 1;
    }
  }
  std::ostream& out = o.out.empty() ? std::cout : file;
  for (const hqp::Solution& s : lines) out << hqp::formatSolutionJson(s, o.lambda) << '\n';
  out.flush();
  if (!out) {
    std::cerr << "hqp-solve: error while writing " << (o.out.empty() ? "standard output" : o.out) << "\n";
    return 1;
  }

  if (o.summary) printSummary(o, entries, lines, results);
  return any_invalid ? 2 : (any_other ? 3 : 0);
}
