// The hqp-solve tool, run as a user runs it: exit codes, one solution line per
// problem in order, invalid problems and non-JSON lines reported and the
// others still solved, and (once the HCOD solver lands) the spec's examples
// solved as their reference solutions say.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "data_paths.hpp"
#include "hqp/hlsp_json.hpp"

namespace {

struct CliRun {
  int rc = -1;
  std::string out;  // standard output
  std::string err;  // standard error
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string tempPath(const std::string& stem) {
  static int counter = 0;
  return ::testing::TempDir() + "hqp_solve_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + stem;
}

// Runs hqp-solve with the given arguments (already quoted where needed).
CliRun hqpSolve(const std::string& args) {
  const std::string out = tempPath(".out"), err = tempPath(".err");
  const std::string command = std::string("\"") + HQP_SOLVE_EXE + "\" " + args + " > \"" + out + "\" 2> \"" + err + "\"";
  const int status = std::system(command.c_str());
  CliRun r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

std::string quoted(const std::string& path) { return "\"" + path + "\""; }
std::string example(const std::string& name) { return hqp::test::dataPath("hlsp_examples/" + name + ".jsonl"); }
std::string badInput(const std::string& file) { return hqp::test::dataPath("bad_inputs/" + file); }

std::vector<hqp::Solution> parseLines(const std::string& text) {
  std::vector<hqp::Solution> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::string error;
    std::optional<hqp::Solution> s = hqp::parseSolutionJson(line, &error);
    EXPECT_TRUE(s) << error << "\n" << line;
    if (s) lines.push_back(std::move(*s));
  }
  return lines;
}

std::vector<hqp::ProblemEntry> problemsOf(const std::string& path) {
  std::vector<hqp::ProblemEntry> entries;
  std::string error;
  EXPECT_TRUE(hqp::readProblemFile(path, entries, error)) << error;
  return entries;
}

const std::set<std::string> kStatuses = {"optimal", "max_iterations", "invalid_input", "unsupported", "numerical_error"};
const std::vector<std::string> kExamples = {"paper_eq", "humanoid", "collision", "traj_humanoid", "degenerate"};

// Checks what holds whatever the solver's state: one line per problem in
// order, known statuses, x and w shaped as the problem when optimal, and the
// exit code consistent with the statuses (0 all optimal, 3 otherwise).
void expectWellFormed(const CliRun& r, const std::vector<hqp::ProblemEntry>& problems, const std::string& method) {
  const std::vector<hqp::Solution> lines = parseLines(r.out);
  ASSERT_EQ(lines.size(), problems.size()) << r.err;
  bool all_optimal = true;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const hqp::Solution& s = lines[i];
    EXPECT_EQ(s.name, problems[i].name);
    EXPECT_TRUE(kStatuses.count(s.status)) << s.status;
    EXPECT_NE(s.status, "invalid_input");
    EXPECT_EQ(s.method, method);
    EXPECT_GE(s.solve_us, 0.0);
    if (s.status != "optimal") {
      all_optimal = false;
      EXPECT_FALSE(s.message.empty());
      continue;
    }
    ASSERT_EQ(s.x.size(), problems[i].problem.n);
    EXPECT_TRUE(s.x.allFinite());
    ASSERT_EQ(s.w.size(), problems[i].problem.levels.size());
  }
  EXPECT_EQ(r.rc, all_optimal ? 0 : 3) << r.err;
}

TEST(HqpSolveCli, HelpAndUsageErrors) {
  CliRun r = hqpSolve("--help");
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("usage: hqp-solve"), std::string::npos);
  EXPECT_NE(r.out.find("--warm-start"), std::string::npos);

  for (const std::string& args : {std::string("--frobnicate ") + quoted(example("paper_eq")),
                                  std::string(""),  // no file
                                  quoted(badInput("does_not_exist.jsonl")),
                                  "--method simplex " + quoted(example("paper_eq")),
                                  "--repeat 0 " + quoted(example("paper_eq")),
                                  "--repeat x " + quoted(example("paper_eq")),
                                  "--out " + quoted("/nonexistent-dir/x.jsonl") + " " + quoted(example("paper_eq")),
                                  quoted(example("paper_eq")) + " " + quoted(example("humanoid"))}) {
    SCOPED_TRACE(args);
    r = hqpSolve(args);
    EXPECT_EQ(r.rc, 1);
    EXPECT_FALSE(r.err.empty());
    EXPECT_TRUE(r.out.empty());
  }
}

TEST(HqpSolveCli, EveryExampleGivesOneLinePerProblem) {
  for (const std::string& name : kExamples) {
    SCOPED_TRACE(name);
    const std::vector<hqp::ProblemEntry> problems = problemsOf(example(name));
    expectWellFormed(hqpSolve(quoted(example(name))), problems, "hcod");
  }
  // Every method, and --method=VALUE spelling.
  for (const std::string method : {"svd", "cod", "cascade"}) {
    SCOPED_TRACE(method);
    expectWellFormed(hqpSolve("--method=" + method + " " + quoted(example("humanoid"))), problemsOf(example("humanoid")), method);
  }
}

TEST(HqpSolveCli, WarmStartRepeatOutAndSummary) {
  const std::string path = example("traj_humanoid");
  const std::vector<hqp::ProblemEntry> problems = problemsOf(path);
  const std::string out = tempPath(".jsonl");
  const CliRun r = hqpSolve("--warm-start --repeat 3 --summary --out " + quoted(out) + " " + quoted(path));
  EXPECT_TRUE(r.out.empty());  // the solutions went to --out
  CliRun from_file = r;
  from_file.out = slurp(out);
  std::remove(out.c_str());
  expectWellFormed(from_file, problems, "hcod");
  // The summary names every problem and level, and counts.
  EXPECT_NE(r.err.find("example-traj-t0000"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("level 3 \"hand\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("60 problems:"), std::string::npos) << r.err;

  // --repeat replays the same solves (see its usage text): it changes the
  // timings, not the solutions, warm-started or cold.
  for (const std::string mode : {"--warm-start", ""}) {
    SCOPED_TRACE(mode);
    const std::vector<hqp::Solution> once = parseLines(hqpSolve(mode + " " + quoted(path)).out);
    const std::vector<hqp::Solution> thrice =
        mode.empty() ? parseLines(hqpSolve("--repeat 3 " + quoted(path)).out) : parseLines(from_file.out);
    ASSERT_EQ(once.size(), thrice.size());
    // Not bit-exact: the two runs lay out the heap differently, which may
    // change the rounding of vectorised sums (never the optimum).
    for (std::size_t i = 0; i < once.size(); ++i) {
      EXPECT_EQ(once[i].status, thrice[i].status) << once[i].name;
      ASSERT_EQ(once[i].x.size(), thrice[i].x.size()) << once[i].name;
      if (once[i].x.size() > 0) {
        EXPECT_LE((once[i].x - thrice[i].x).lpNorm<Eigen::Infinity>(), 1e-6 * (1 + once[i].x.lpNorm<Eigen::Infinity>()))
            << once[i].name;
      }
    }
  }
}

TEST(HqpSolveCli, ReadsStandardInput) {
  const CliRun r = hqpSolve("--lambda - < " + quoted(example("paper_eq")));
  expectWellFormed(r, problemsOf(example("paper_eq")), "hcod");
}

TEST(HqpSolveCli, InvalidProblemsAndNonJsonLines) {
  const CliRun r = hqpSolve(quoted(badInput("mixed.jsonl")));
  EXPECT_EQ(r.rc, 2);
  const std::vector<hqp::Solution> lines = parseLines(r.out);
  ASSERT_EQ(lines.size(), 4u);  // lines 1, 2, 4, 5 (3 is blank)
  EXPECT_EQ(lines[0].name, "good-1");
  EXPECT_NE(lines[0].status, "invalid_input");  // still solved
  EXPECT_EQ(lines[1].name, "line 2");
  EXPECT_EQ(lines[1].status, "invalid_input");
  EXPECT_EQ(lines[1].message.rfind("line 2", 0), 0u) << lines[1].message;
  EXPECT_EQ(lines[2].name, "bad-row");
  EXPECT_EQ(lines[2].status, "invalid_input");
  EXPECT_NE(lines[2].message.find(R"(line 4: level 1 ("b"), row 0, field "A")"), std::string::npos) << lines[2].message;
  EXPECT_TRUE(lines[2].x.size() == 0 && lines[2].w.empty());
  EXPECT_EQ(lines[3].name, "good-2");
  EXPECT_NE(lines[3].status, "invalid_input");
}

TEST(HqpSolveCli, EveryBadInputFileIsRefusedWithExit2) {
  for (const char* file : {"row_too_short.json", "lb_greater_than_ub.json", "nan_string_in_A.json", "nan_literal_in_A.json",
                           "infinite_in_A.json", "missing_A.json", "missing_ub.json", "lb_wrong_length.json",
                           "ub_not_number.json", "row_ids_not_integer.json", "n_zero.json", "n_not_integer.json",
                           "missing_format.json", "wrong_format.json", "missing_n.json", "no_levels.json",
                           "broken_pretty.json", "n_too_large.json", "row_ids_duplicate.json"}) {
    SCOPED_TRACE(file);
    const CliRun r = hqpSolve(quoted(badInput(file)));
    EXPECT_EQ(r.rc, 2);
    const std::vector<hqp::Solution> lines = parseLines(r.out);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_EQ(lines[0].status, "invalid_input");
    EXPECT_EQ(lines[0].message.rfind("line ", 0), 0u) << lines[0].message;
    const bool located = lines[0].message.find("field \"") != std::string::npos ||
                         lines[0].message.find("not valid JSON") != std::string::npos;
    EXPECT_TRUE(located) << lines[0].message;
  }
}

TEST(HqpSolveCli, SizesAndIdsItCannotServeAreRefusedWithTheirReason) {
  // A workspace larger than the machine's memory: refused before any allocation.
  CliRun r = hqpSolve(quoted(badInput("n_too_large.json")));
  EXPECT_EQ(r.rc, 2);
  std::vector<hqp::Solution> lines = parseLines(r.out);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].message.find("n = 2000000 needs about"), std::string::npos) << lines[0].message;
  EXPECT_NE(lines[0].message.find("GB of memory"), std::string::npos) << lines[0].message;
  // Two rows with one id: the row and the other row are named.
  r = hqpSolve(quoted(badInput("row_ids_duplicate.json")));
  EXPECT_EQ(r.rc, 2);
  lines = parseLines(r.out);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].message.find("row 2, field \"row_ids\": id 7 is also the id of row 0"), std::string::npos)
      << lines[0].message;
}

TEST(HqpSolveCli, AnAllocationThatFailsRefusesThatProblemOnly) {
  // Under a 1 GB address-space limit, n = 4000 passes the memory check (it is
  // against the machine's memory) but cannot be served: that problem is
  // refused, the next one is solved, the tool exits 2, no abort. HcodSolver
  // refuses it itself (its workspace), the cascade through hqp-solve's catch
  // (its dense QPs allocate as it solves).
  const std::string file = tempPath(".jsonl");
  {
    std::ofstream f(file);
    f << R"({"format":"hlsp/1","name":"big","n":4000,"levels":[{"name":"row","A":[[)";
    for (int j = 0; j < 4000; ++j) f << (j ? ",1" : "1");
    f << R"(]],"lb":[1],"ub":[1]}]})" << "\n"
      << R"({"format":"hlsp/1","name":"small","n":2,"levels":[{"name":"l","A":[[1,0]],"lb":[0.5],"ub":[1]}]})" << "\n";
  }
  for (const auto& [method, says] : {std::pair<std::string, std::string>{"hcod", "while sizing the solver's workspace"},
                                     {"cascade", "out of memory while solving it"}}) {
    SCOPED_TRACE(method);
    const std::string out = tempPath(".out");
    const std::string command = "ulimit -v 1000000 && \"" + std::string(HQP_SOLVE_EXE) + "\" --method " + method + " " +
                                quoted(file) + " > " + quoted(out) + " 2>&1";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    const std::vector<hqp::Solution> lines = parseLines(slurp(out));
    std::remove(out.c_str());
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[0].status, "invalid_input");
    EXPECT_NE(lines[0].message.find(says), std::string::npos) << lines[0].message;
    EXPECT_EQ(lines[0].message.rfind("line 1: field \"n\": ", 0), 0u) << lines[0].message;
    EXPECT_EQ(lines[1].status, "optimal");
    ASSERT_EQ(lines[1].x.size(), 2);
    EXPECT_NEAR(lines[1].x[0], 0.5, 1e-12);
  }
  std::remove(file.c_str());
}

// Violation of each row, v_i = max(lb_i - a_i x, 0, a_i x - ub_i), per level.
std::vector<Eigen::VectorXd> violations(const hqp::Problem& p, const Eigen::VectorXd& x) {
  std::vector<Eigen::VectorXd> v;
  for (const hqp::Level& l : p.levels) {
    const Eigen::VectorXd ax = l.A * x;
    v.push_back((l.lb - ax).cwiseMax(ax - l.ub).cwiseMax(0.0));
  }
  return v;
}

// The spec's rule: two solutions agree when every level's violation vector
// agrees within 1e-6 (1 + |bounds|). Fails until the HCOD solver is in.
void expectMatchesReference(const std::string& name, const std::string& options) {
  SCOPED_TRACE(name + " " + options);
  const std::vector<hqp::ProblemEntry> problems = problemsOf(example(name));
  std::vector<hqp::Solution> refs;
  std::string error;
  ASSERT_TRUE(hqp::readSolutionFile(hqp::test::dataPath("hlsp_examples/" + name + ".ref.jsonl"), refs, error)) << error;
  const CliRun r = hqpSolve("--method hcod " + options + " " + quoted(example(name)));
  EXPECT_EQ(r.rc, 0) << r.err;
  const std::vector<hqp::Solution> ours = parseLines(r.out);
  ASSERT_EQ(ours.size(), problems.size());
  ASSERT_EQ(refs.size(), problems.size());
  std::string not_optimal;  // one failure per file, not one per problem
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const hqp::Problem& p = problems[i].problem;
    if (ours[i].status != "optimal" || ours[i].x.size() != p.n) {
      not_optimal += "\n  " + p.name + ": " + ours[i].status + " (" + ours[i].message + ")";
      continue;
    }
    const std::vector<Eigen::VectorXd> v = violations(p, ours[i].x), v_ref = violations(p, refs[i].x);
    for (std::size_t k = 0; k < p.levels.size(); ++k) {
      // The worst row of the level, as a multiple of its tolerance (one failure per level).
      const hqp::Level& l = p.levels[k];
      double worst = 0;
      int worst_row = -1;
      for (int j = 0; j < l.rows(); ++j) {
        double bound = 0;
        if (std::isfinite(l.lb[j])) bound = std::max(bound, std::abs(l.lb[j]));
        if (std::isfinite(l.ub[j])) bound = std::max(bound, std::abs(l.ub[j]));
        double ratio = std::abs(v[k][j] - v_ref[k][j]) / (1e-6 * (1 + bound));
        if (std::isnan(ratio)) ratio = std::numeric_limits<double>::infinity();
        if (ratio > worst) worst = ratio, worst_row = j;
      }
      EXPECT_LE(worst, 1.0) << p.name << ", level " << k << " (\"" << l.name << "\"), row " << worst_row
                            << ": violation " << v[k][worst_row] << ", reference " << v_ref[k][worst_row];
    }
  }
  EXPECT_TRUE(not_optimal.empty()) << "not optimal:" << not_optimal;
}

TEST(HqpSolveCli, HcodMatchesTheReferenceSolutions) {
  for (const std::string& name : kExamples) expectMatchesReference(name, "");
  expectMatchesReference("traj_humanoid", "--warm-start");
}

}  // namespace
