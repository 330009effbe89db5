#include "command_policy.hpp"

#include <cmath>

namespace hqp::components {

uint64_t periods_in(double ms, double rate_hz) {
  // A small slack so that 20 ms at 1 kHz is 20 periods, not 19 by rounding.
  return static_cast<uint64_t>(std::floor(ms * 1e-3 * rate_hz + 1e-9));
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
