// The HCOD solver on the spec's example sets (tests/data/hlsp_examples, a copy
// of shared/spec/examples), compared level by level with their independently
// computed references, and certified by per-level KKT conditions.
#include <gtest/gtest.h>

#include "data_paths.hpp"
#include "hqp/hcod_solver.hpp"
#include "hqp/hlsp_json.hpp"
#include "kkt_certificate.hpp"

namespace hqp {
namespace {

struct ExampleSet {
  std::vector<ProblemEntry> problems;
  std::vector<Solution> references;
};

ExampleSet load(const std::string& name) {
  ExampleSet set;
  std::string error;
  EXPECT_TRUE(readProblemFile(test::dataPath("hlsp_examples/" + name + ".jsonl"), set.problems, error)) << error;
  EXPECT_TRUE(readSolutionFile(test::dataPath("hlsp_examples/" + name + ".ref.jsonl"), set.references, error)) << error;
  EXPECT_EQ(set.problems.size(), set.references.size());
  return set;
}

void checkSet(const std::string& name, bool warm) {
  const ExampleSet set = load(name);
  SolverOptions options;
  options.time_warm_start = warm;
  HcodSolver solver(options);
  for (std::size_t i = 0; i < set.problems.size(); ++i) {
    ASSERT_TRUE(set.problems[i].ok()) << set.problems[i].error->message;
    const Problem& p = set.problems[i].problem;
    const Result& r = solver.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << p.name << ": " << r.message;
    const auto cmp = test::compareViolations(p, r.w, set.references[i].w);
    EXPECT_TRUE(cmp.agree) << p.name << ": " << cmp.message;
    // The references are minimum-norm optima: so must ours be.
    EXPECT_LT((r.u - set.references[i].x).norm(), 1e-6 * (1 + set.references[i].x.norm())) << p.name;
    test::KktOptions kkt;
    kkt.check_minimum_norm = true;
    const auto report = test::checkKkt(p, r.u, kkt);
    EXPECT_TRUE(report.pass) << p.name << "\n" << report.summary();
  }
}

class Examples : public ::testing::TestWithParam<std::string> {};

TEST_P(Examples, ColdMatchesReference) { checkSet(GetParam(), false); }
TEST_P(Examples, TimeWarmStartMatchesReference) { checkSet(GetParam(), true); }

INSTANTIATE_TEST_SUITE_P(Hlsp, Examples,
                         ::testing::Values("paper_eq", "humanoid", "collision", "traj_humanoid", "degenerate"));

}  // namespace
}  // namespace hqp
