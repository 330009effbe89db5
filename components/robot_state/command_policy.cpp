#include "command_policy.hpp"

#include <cmath>
#include <limits>

namespace hqp::components {

uint64_t periods_in(double ms, double rate_hz) {
  // A small slack so that 20 ms at 1 kHz is 20 periods, not 19 by rounding.
  const double periods = std::floor(ms * 1e-3 * rate_hz + 1e-9);
  // A limit beyond any count of states (1e300 ms, infinity) is no limit; the conversion of a
  // double beyond uint64's range is undefined, so it is saturated first.
  if (!(periods < 1.8e19)) return std::numeric_limits<uint64_t>::max();
  return periods > 0 ? static_cast<uint64_t>(periods) : 0;
}

int64_t saturating_ns(double ms) {
  const double ns = std::round(ms * 1e6);
  if (!(ns < 9.2e18)) return std::numeric_limits<int64_t>::max();
  return ns > 0 ? static_cast<int64_t>(ns) : 0;
}

Drive choose_drive(Drive current, const CommandFacts& cmd, uint64_t producing_seq, const CommandLimits& limits) {
  if (!cmd.have) return current;
  if (cmd.since_received_ns > limits.timeout_ns) return Drive::kRest;
  if (cmd.hold) return Drive::kHold;
  if (cmd.state_seq == 0) return Drive::kTracking;
  // A state not published yet by this process (>= producing_seq) is another run's.
  if (cmd.state_seq >= producing_seq) return Drive::kStale;
  return producing_seq - cmd.state_seq > limits.max_age_states ? Drive::kStale : Drive::kTracking;
}

}  // namespace hqp::components
