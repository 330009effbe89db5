// libFuzzer target: bytes -> parseProblemText (the hqp-solve reader) -> every problem that it
// accepts is solved by the HCOD solver cold, time-warm along the input's problems, and damped.
// Built with AddressSanitizer and UndefinedBehaviorSanitizer by run_fuzz_hlsp.sh, so that an
// out-of-bounds access or an overflow that does not crash is still a finding. A status other
// than optimal is fine (refused input, iteration cap); an optimal u that is not finite aborts.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "hqp/hcod_solver.hpp"
#include "hqp/hlsp_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<hqp::ProblemEntry> entries = hqp::parseProblemText(text);
  hqp::SolverOptions options;
  options.compute_multipliers = true;
  hqp::HcodSolver warm(options);  // along the file, as hqp-solve --warm-start
  for (const hqp::ProblemEntry& e : entries) {
    if (!e.ok()) continue;
    const hqp::Problem& p = e.problem;
    // Small problems only: the point is the paths, and big ones slow the search down.
    long rows = 0;
    for (const hqp::Level& l : p.levels) rows += l.rows();
    if (p.n > 60 || rows > 300 || p.levels.size() > 12) continue;
    hqp::SolverOptions cold_options = options;
    cold_options.time_warm_start = false;
    hqp::HcodSolver cold(cold_options);
    for (const hqp::Result* r : {&cold.solve(p), &warm.solve(p)})
      if (r->status == hqp::Status::Optimal && !r->u.allFinite()) std::abort();
    hqp::SolverOptions damped_options = cold_options;
    damped_options.damping = 0.01;
    hqp::HcodSolver damped(damped_options);
    damped.solve(p);
  }
  return 0;
}
