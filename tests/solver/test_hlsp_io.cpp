// HLSP file I/O: the spec's examples parse, problems and solutions round-trip
// exactly, and every bad input is refused with a message naming level, row
// and field.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "data_paths.hpp"
#include "hqp/hlsp_json.hpp"

namespace {

using hqp::ProblemEntry;

const std::vector<std::pair<std::string, int>> kExamples = {
    {"paper_eq", 10}, {"humanoid", 10}, {"collision", 10}, {"traj_humanoid", 60}, {"degenerate", 10}};

std::vector<ProblemEntry> readProblems(const std::string& relative) {
  std::vector<ProblemEntry> entries;
  std::string error;
  EXPECT_TRUE(hqp::readProblemFile(hqp::test::dataPath(relative), entries, error)) << error;
  return entries;
}

TEST(HlspIo, ParsesTheSpecExample) {
  const ProblemEntry e = hqp::parseProblemJson(R"({
    "format": "hlsp/1", "name": "talos-reach-t0000", "n": 3,
    "levels": [
      { "name": "bounds", "A": [[1, 0, 0], [0, 1, 0]], "lb": [-1, null], "ub": [ 1, 0.5] },
      { "name": "target", "A": [[1, 1, 1]], "lb": [2], "ub": [2] } ] })");
  ASSERT_TRUE(e.ok()) << e.error->message;
  EXPECT_EQ(e.name, "talos-reach-t0000");
  const hqp::Problem& p = e.problem;
  EXPECT_EQ(p.n, 3);
  ASSERT_EQ(p.levels.size(), 2u);
  EXPECT_EQ(p.levels[0].name, "bounds");
  EXPECT_EQ(p.levels[0].rows(), 2);
  EXPECT_EQ(p.levels[0].lb[1], -hqp::kInf);
  EXPECT_EQ(p.levels[0].ub[1], 0.5);
  EXPECT_TRUE(p.levels[1].isEquality(0));
  EXPECT_TRUE(p.levels[0].row_ids.empty());
}

TEST(HlspIo, ParsesEveryExampleFile) {
  for (const auto& [name, count] : kExamples) {
    const std::vector<ProblemEntry> entries = readProblems("hlsp_examples/" + name + ".jsonl");
    ASSERT_EQ(entries.size(), static_cast<std::size_t>(count)) << name;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      ASSERT_TRUE(entries[i].ok()) << name << ": " << entries[i].error->message;
      EXPECT_EQ(entries[i].line, static_cast<int>(i) + 1);
      EXPECT_EQ(entries[i].name, entries[i].problem.name);
      EXPECT_FALSE(entries[i].problem.levels.empty());
    }
  }
  const std::vector<ProblemEntry> humanoid = readProblems("hlsp_examples/humanoid.jsonl");
  const hqp::Problem& p = humanoid[0].problem;
  EXPECT_EQ(p.name, "example-humanoid-0000");
  EXPECT_EQ(p.n, 36);
  ASSERT_EQ(p.levels.size(), 5u);
  EXPECT_EQ(p.levels[0].name, "joint-limits");
  EXPECT_EQ(p.levels[0].rows(), 30);
  EXPECT_EQ(p.levels[4].rows(), 36);
  // collision.jsonl has one-sided rows, written with null.
  const std::vector<ProblemEntry> collision = readProblems("hlsp_examples/collision.jsonl");
  bool any_infinite = false;
  for (const hqp::Level& l : collision[0].problem.levels)
    any_infinite = any_infinite || (l.lb.array() == -hqp::kInf).any() || (l.ub.array() == hqp::kInf).any();
  EXPECT_TRUE(any_infinite);
}

TEST(HlspIo, ReadsTheReferenceSolutions) {
  for (const auto& [name, count] : kExamples) {
    std::vector<hqp::Solution> refs;
    std::string error;
    ASSERT_TRUE(hqp::readSolutionFile(hqp::test::dataPath("hlsp_examples/" + name + ".ref.jsonl"), refs, error)) << error;
    const std::vector<ProblemEntry> problems = readProblems("hlsp_examples/" + name + ".jsonl");
    ASSERT_EQ(refs.size(), static_cast<std::size_t>(count));
    for (std::size_t i = 0; i < refs.size(); ++i) {
      EXPECT_EQ(refs[i].name, problems[i].name);
      EXPECT_EQ(refs[i].status, "optimal");
      EXPECT_EQ(refs[i].x.size(), problems[i].problem.n);
      ASSERT_EQ(refs[i].w.size(), problems[i].problem.levels.size());
      for (std::size_t k = 0; k < refs[i].w.size(); ++k) EXPECT_EQ(refs[i].w[k].size(), problems[i].problem.levels[k].rows());
    }
  }
}

TEST(HlspIo, PrettyPrintedObjectAndJsonLines) {
  const std::string pretty = "\n\n{\n  \"format\": \"hlsp/1\",\n  \"n\": 1,\n  \"levels\": [\n"
                             "    {\"A\": [[2]], \"lb\": [1], \"ub\": [null]}\n  ]\n}\n";
  std::vector<ProblemEntry> e = hqp::parseProblemText(pretty);
  ASSERT_EQ(e.size(), 1u);
  ASSERT_TRUE(e[0].ok()) << e[0].error->message;
  EXPECT_EQ(e[0].line, 3);
  EXPECT_EQ(e[0].name, "line 3");  // no "name": the entry is named after its line
  EXPECT_EQ(e[0].problem.levels[0].ub[0], hqp::kInf);

  const std::string one = R"({"format":"hlsp/1","name":"p","n":1,"levels":[{"A":[[1]],"lb":[0],"ub":[0]}]})";
  e = hqp::parseProblemText(one + "\n\n   \n" + one + "\r\n[1, 2]\n");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].line, 1);
  EXPECT_EQ(e[1].line, 4);
  EXPECT_TRUE(e[0].ok() && e[1].ok());
  ASSERT_FALSE(e[2].ok());
  EXPECT_EQ(e[2].line, 5);
  EXPECT_NE(e[2].error->message.find("expected a problem object"), std::string::npos) << e[2].error->message;

  EXPECT_TRUE(hqp::parseProblemText("").empty());
  EXPECT_TRUE(hqp::parseProblemText(" \n\n").empty());
}

TEST(HlspIo, RowIdsExtension) {
  ProblemEntry e = hqp::parseProblemJson(
      R"({"format":"hlsp/1","n":2,"levels":[{"A":[[1,0],[0,1]],"lb":[0,0],"ub":[1,1],"row_ids":[17,-4]}]})");
  ASSERT_TRUE(e.ok()) << e.error->message;
  EXPECT_EQ(e.problem.levels[0].row_ids, (std::vector<std::int64_t>{17, -4}));
  e = hqp::parseProblemJson(R"({"format":"hlsp/1","n":2,"levels":[{"A":[[1,0]],"lb":[0],"ub":[1],"row_ids":[1,2]}]})");
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error->field, "row_ids");
  EXPECT_EQ(e.error->level, 0);
}

// A problem with awkward numbers: infinities, tiny and huge magnitudes, row ids.
hqp::Problem awkwardProblem() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  hqp::Problem p;
  p.name = "round \"trip\"";
  p.n = 4;
  for (int k = 0; k < 3; ++k) {
    hqp::Level l("level-" + std::to_string(k), p.n);
    for (int i = 0; i < 3; ++i) {
      Eigen::RowVectorXd a(p.n);
      for (int j = 0; j < p.n; ++j) a[j] = u(rng) * std::pow(10.0, 40 * u(rng));
      const double lo = u(rng) / 3, hi = lo + std::abs(u(rng)) * 1e-17 + 1e-300;
      l.addRow(a, i == 1 ? -hqp::kInf : lo, i == 2 ? hqp::kInf : hi, k == 1 ? std::optional<std::int64_t>(100 + i) : std::nullopt);
    }
    p.levels.push_back(l);
  }
  p.levels.emplace_back("empty", p.n);
  return p;
}

TEST(HlspIo, ProblemRoundTripIsExact) {
  const hqp::Problem p = awkwardProblem();
  const std::string line = hqp::formatProblemJson(p);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const ProblemEntry e = hqp::parseProblemJson(line);
  ASSERT_TRUE(e.ok()) << e.error->message;
  const hqp::Problem& q = e.problem;
  EXPECT_EQ(q.name, p.name);
  EXPECT_EQ(q.n, p.n);
  ASSERT_EQ(q.levels.size(), p.levels.size());
  for (std::size_t k = 0; k < p.levels.size(); ++k) {
    EXPECT_EQ(q.levels[k].name, p.levels[k].name);
    EXPECT_EQ(q.levels[k].A, p.levels[k].A);  // bit-exact
    EXPECT_EQ(q.levels[k].lb, p.levels[k].lb);
    EXPECT_EQ(q.levels[k].ub, p.levels[k].ub);
    EXPECT_EQ(q.levels[k].row_ids, p.levels[k].row_ids);
  }
}

TEST(HlspIo, SolutionRoundTripIsExact) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  hqp::Solution s;
  s.name = "t0001";
  s.status = "max_iterations";
  s.message = "cap of 120 iterations reached";
  s.x = Eigen::VectorXd(6);
  for (int i = 0; i < 6; ++i) s.x[i] = u(rng) * std::pow(10.0, 300 * u(rng));
  s.x[5] = std::numeric_limits<double>::denorm_min();
  s.w = {Eigen::VectorXd::Zero(2), Eigen::VectorXd(), Eigen::VectorXd::Constant(1, 1.0 / 3.0)};
  s.iterations = 12;
  s.solve_us = 2.0 / 7.0;
  s.method = "hcod";
  s.active = {{{0, hqp::BoundSide::Lower}, {1, hqp::BoundSide::Upper}}, {}, {{0, hqp::BoundSide::Equality}}};
  s.lambda = {Eigen::VectorXd::Constant(2, 0.1), Eigen::VectorXd(), Eigen::VectorXd::Constant(3, -1e-20)};

  const std::string line = hqp::formatSolutionJson(s, /*write_lambda=*/true);
  EXPECT_EQ(line.rfind(R"({"format":"hlsp-solution/1","name":"t0001","status":"max_iterations","message":)", 0), 0u) << line;
  std::string error;
  const std::optional<hqp::Solution> r = hqp::parseSolutionJson(line, &error);
  ASSERT_TRUE(r) << error;
  EXPECT_EQ(r->name, s.name);
  EXPECT_EQ(r->status, s.status);
  EXPECT_EQ(r->message, s.message);
  EXPECT_EQ(r->x, s.x);  // bit-exact
  ASSERT_EQ(r->w.size(), s.w.size());
  for (std::size_t k = 0; k < s.w.size(); ++k) EXPECT_EQ(r->w[k], s.w[k]);
  EXPECT_EQ(r->iterations, s.iterations);
  EXPECT_EQ(r->solve_us, s.solve_us);
  EXPECT_EQ(r->method, "hcod");
  ASSERT_EQ(r->active.size(), 3u);
  EXPECT_EQ(r->active[0][1].row, 1);
  EXPECT_EQ(r->active[0][1].side, hqp::BoundSide::Upper);
  EXPECT_EQ(r->active[2][0].side, hqp::BoundSide::Equality);
  ASSERT_EQ(r->lambda.size(), 3u);
  EXPECT_EQ(r->lambda[2], s.lambda[2]);
}

TEST(HlspIo, SolutionLineFollowsTheSpec) {
  hqp::Solution s;
  s.name = "a";
  s.x = (Eigen::VectorXd(3) << 1.0, 0.5, 0.5).finished();
  s.w = {Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(1)};
  s.iterations = 3;
  s.solve_us = 2.1;
  s.lambda = {Eigen::VectorXd::Zero(1)};
  // Optimal: no message, no extension asked for, no lambda unless asked.
  EXPECT_EQ(hqp::formatSolutionJson(s),
            R"({"format":"hlsp-solution/1","name":"a","status":"optimal","x":[1.0,0.5,0.5],"w":[[0.0,0.0],[0.0]],"iterations":3,"solve_us":2.1})");
  // A non-optimal status always carries a message; a non-finite x reads back as NaN.
  s.status = "numerical_error";
  s.x[1] = std::numeric_limits<double>::quiet_NaN();
  const std::string line = hqp::formatSolutionJson(s);
  EXPECT_NE(line.find(R"("message":"numerical_error")"), std::string::npos) << line;
  const std::optional<hqp::Solution> r = hqp::parseSolutionJson(line);
  ASSERT_TRUE(r);
  EXPECT_TRUE(std::isnan(r->x[1]));

  std::string error;
  EXPECT_FALSE(hqp::parseSolutionJson(R"({"format":"hlsp/1"})", &error));
  EXPECT_NE(error.find("format"), std::string::npos);
  EXPECT_FALSE(hqp::parseSolutionJson("nope", &error));
}

TEST(HlspIo, SolutionFromResult) {
  hqp::Result r;
  r.status = hqp::Status::Unsupported;
  r.message = "equalities only";
  r.u = Eigen::VectorXd::Ones(2);
  r.w = {Eigen::VectorXd::Zero(1)};
  r.iterations = 4;
  r.timings.total_us = 12.5;
  const hqp::Solution s = hqp::solutionFromResult("p", r, "svd");
  EXPECT_EQ(s.status, "unsupported");
  EXPECT_EQ(s.message, "equalities only");
  EXPECT_EQ(s.solve_us, 12.5);
  EXPECT_EQ(s.iterations, 4);
  EXPECT_EQ(s.method, "svd");
}

struct BadCase {
  const char* file;
  int level;
  int row;
  const char* field;
  const char* says;  // a part of the message
};

TEST(HlspIo, BadInputsNameLevelRowAndField) {
  const BadCase cases[] = {
      {"row_too_short", 2, 3, "A", R"(level 2 ("hand"), row 3, field "A": row has 2 entries, expected n = 3)"},
      {"lb_greater_than_ub", 1, 1, "lb", R"(level 1 ("target"), row 1, field "lb": lb = 3 is greater than ub = 1)"},
      {"nan_string_in_A", 1, 0, "A", R"(row 0, field "A": entry 1 is string "NaN", expected a number)"},
      {"nan_literal_in_A", 1, 1, "A", R"(level 1 ("target"), row 1, field "A": entry 1 is nan)"},
      {"infinite_in_A", 0, 1, "A", R"(level 0 ("bounds"), row 1, field "A": entry 1 is inf)"},
      {"missing_A", 1, -1, "A", R"(level 1 ("target"), field "A": missing field)"},
      {"missing_ub", 1, -1, "ub", R"(level 1 ("target"), field "ub": missing field)"},
      {"lb_wrong_length", 1, -1, "lb", "has 2 entries for 1 rows"},
      {"ub_not_number", 0, 1, "ub", R"(row 1, field "ub": expected a number or null, got boolean true)"},
      {"row_ids_not_integer", 1, 0, "row_ids", R"(expected an integer, got string "a")"},
      {"row_ids_duplicate", 0, 2, "row_ids", R"(level 0 ("bounds"), row 2, field "row_ids": id 7 is also the id of row 0)"},
      {"n_too_large", -1, -1, "n", "n = 2000000 needs about"},
      {"n_zero", -1, -1, "n", R"(field "n": must be at least 1, got 0)"},
      {"n_not_integer", -1, -1, "n", "expected an integer, got number 2.5"},
      {"missing_format", -1, -1, "format", "missing field"},
      {"wrong_format", -1, -1, "format", R"(is string "hlsp/2", expected "hlsp/1")"},
      {"missing_n", -1, -1, "n", "missing field"},
      {"no_levels", -1, -1, "levels", "at least one level"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.file);
    const std::vector<ProblemEntry> e = readProblems(std::string("bad_inputs/") + c.file + ".json");
    ASSERT_EQ(e.size(), 1u);
    ASSERT_FALSE(e[0].ok());
    EXPECT_EQ(e[0].name, c.file);  // the name is read before anything can fail
    EXPECT_EQ(e[0].error->level, c.level);
    EXPECT_EQ(e[0].error->row, c.row);
    EXPECT_EQ(e[0].error->field, c.field);
    EXPECT_NE(e[0].error->message.find(c.says), std::string::npos) << e[0].error->message;
  }
}

TEST(HlspIo, LinesThatAreNotJsonAreReportedWithTheirNumber) {
  const std::vector<ProblemEntry> e = readProblems("bad_inputs/mixed.jsonl");
  ASSERT_EQ(e.size(), 4u);  // the blank line 3 is skipped
  EXPECT_TRUE(e[0].ok());
  EXPECT_EQ(e[0].name, "good-1");
  ASSERT_FALSE(e[1].ok());
  EXPECT_EQ(e[1].line, 2);
  EXPECT_EQ(e[1].name, "line 2");
  EXPECT_EQ(e[1].error->field, "json");
  EXPECT_EQ(e[1].error->message.rfind("line 2, column ", 0), 0u) << e[1].error->message;
  EXPECT_NE(e[1].error->message.find("not valid JSON"), std::string::npos);
  ASSERT_FALSE(e[2].ok());
  EXPECT_EQ(e[2].line, 4);
  EXPECT_EQ(e[2].name, "bad-row");
  EXPECT_NE(e[2].error->message.find(R"(level 1 ("b"), row 0, field "A": row has 3 entries, expected n = 2)"),
            std::string::npos)
      << e[2].error->message;
  EXPECT_TRUE(e[3].ok());
  EXPECT_EQ(e[3].line, 5);

  // A single pretty-printed object with a syntax error: one entry, error located.
  const std::vector<ProblemEntry> b = readProblems("bad_inputs/broken_pretty.json");
  ASSERT_EQ(b.size(), 1u);
  ASSERT_FALSE(b[0].ok());
  EXPECT_EQ(b[0].name, "line 1");
  EXPECT_NE(b[0].error->message.find("line 6, column"), std::string::npos) << b[0].error->message;
}

TEST(HlspIo, MissingFileIsAnIoError) {
  std::vector<ProblemEntry> entries;
  std::string error;
  EXPECT_FALSE(hqp::readProblemFile(hqp::test::dataPath("bad_inputs/does_not_exist.json"), entries, error));
  EXPECT_NE(error.find("does_not_exist.json"), std::string::npos);
  std::vector<hqp::Solution> solutions;
  EXPECT_FALSE(hqp::readSolutionFile(hqp::test::dataPath("bad_inputs/does_not_exist.jsonl"), solutions, error));
}

}  // namespace
