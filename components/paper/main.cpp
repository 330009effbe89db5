// hqp-paper: the ICRA 2010 humanoid experiment offline (one process, no DDS): see paper_runner.hpp
// and docs/paper-reproduction.md.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <stdexcept>
#include <string>

#include "hqp/hlsp_json.hpp"
#include "hqp_cli/parse.hpp"
#include "paper_runner.hpp"

namespace {

void usage(FILE* f) {
  std::fprintf(f,
               "usage: hqp-paper --scenario FILE [--out DIR] [--solver warm|stage|scratch|cascade]\n"
               "                 [--steps N] [--stage-costs] [--equality-costs] [--problems FILE] [--quiet]\n"
               "  --scenario FILE    target schedule + stack (components/config/paper_scenario.json)\n"
               "  --out DIR          writes DIR/steps.csv and DIR/summary.json (+ DIR/fig1.dat with --stage-costs)\n"
               "  --solver M         the solver of the loop: HCOD with both warm starts (warm, default), level\n"
               "                     warm start only (stage), none (scratch), or the cascade baseline\n"
               "  --steps N          run only the first N steps\n"
               "  --stage-costs      also time the stack truncated to 1..K levels with every variant (Fig. 1)\n"
               "  --equality-costs   also time the equality-only levels with HCOD, SVD and COD recursions\n"
               "  --problems FILE    writes every step's problem, as the loop solves it, to FILE (HLSP JSON\n"
               "                     Lines, one problem per step: a trajectory for hqp-bench --file or\n"
               "                     hqp-solve --warm-start)\n"
               "  --quiet            no summary line\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_file, out_dir, problems_file;
  hqp::paper::RunOptions opt;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "hqp-paper: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (a == "--scenario") scenario_file = value();
      else if (a == "--out") out_dir = value();
      else if (a == "--solver") opt.mode = hqp::paper::solverModeFromString(value());
      else if (a == "--steps") opt.steps = hqp::cli::integer_arg("", value());
      else if (a == "--stage-costs") opt.stage_costs = true;
      else if (a == "--equality-costs") opt.equality_costs = true;
      else if (a == "--problems") problems_file = value();
      else if (a == "--quiet") quiet = true;
      else if (a == "--help" || a == "-h") {
        usage(stdout);
        return 0;
      } else {
        std::fprintf(stderr, "hqp-paper: unknown argument '%s'\n", a.c_str());
        usage(stderr);
        return 2;
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hqp-paper: %s: %s\n", a.c_str(), e.what());
      return 2;
    }
  }
  if (scenario_file.empty()) {
    usage(stderr);
    return 2;
  }
  try {
    const hqp::paper::Scenario s = hqp::paper::loadScenario(scenario_file);
    std::ofstream problems;
    if (!problems_file.empty()) {
      problems.open(problems_file);
      if (!problems) throw std::runtime_error("cannot write the problem file '" + problems_file + "'");
      opt.on_problem = [&](int step, const hqp::Problem& p) {
        hqp::Problem named = p;
        named.name = "step-" + std::to_string(step);
        problems << hqp::formatProblemJson(named) << '\n';
      };
    }
    const hqp::paper::RunOutput out = hqp::paper::runScenario(s, opt);
    const std::string summary = out_dir.empty() ? std::string() : hqp::paper::writeOutputs(s, opt, out, out_dir);
    if (problems.is_open()) {
      problems.close();
      if (!problems) throw std::runtime_error("writing the problem file '" + problems_file + "' failed");
      std::fprintf(stderr, "hqp-paper: %zu problems written to %s\n", out.steps.size(), problems_file.c_str());
    }
    if (!quiet) {
      if (!summary.empty()) std::printf("%s\n", summary.c_str());
      else std::printf("%zu steps, final hand error %.3e\n", out.steps.size(), out.final_hand_error);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hqp-paper: %s\n", e.what());
    return 1;
  }
  return 0;
}
