#include "hqp/options.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace hqp {

std::optional<std::string> checkOptions(const SolverOptions& o) {
  auto bad = [](const char* name, double v) {
    // The shortest digits that read back as v: -0.1, not -0.10000000000000001.
    std::ostringstream why;
    for (int digits = 1; digits <= 17; ++digits) {
      why.str("");
      why.precision(digits);
      why << v;
      if (!std::isfinite(v) || std::strtod(why.str().c_str(), nullptr) == v) break;
    }
    return "SolverOptions::" + std::string(name) + " must be finite and >= 0, got " + why.str();
  };
  const std::pair<const char*, double> non_negative[] = {{"rank_threshold", o.rank_threshold},
                                                         {"feasibility_tolerance", o.feasibility_tolerance},
                                                         {"multiplier_tolerance", o.multiplier_tolerance},
                                                         {"damping", o.damping}};
  for (const auto& [name, v] : non_negative)
    if (!(std::isfinite(v) && v >= 0)) return bad(name, v);
  if (o.max_iterations < 0)
    return "SolverOptions::max_iterations must be >= 0 (0: the default cap), got " + std::to_string(o.max_iterations);
  return std::nullopt;
}

const SolverOptions& validOptions(const SolverOptions& options) {
  if (auto why = checkOptions(options)) throw std::invalid_argument(*why);
  return options;
}

}  // namespace hqp
