// Which velocity robot_state applies in a cycle: the latest accepted command, or zero. Kept
// apart from the loop (control_loop.cpp) so that the rule is tested without DDS or a clock
// (tests/components/test_command_policy.cpp).
//
// A tracking command is applied only while it is fresh in two senses:
// - it arrived less than the command timeout ago (a live commander), and
// - the state it answers is at most `max_age_states` states older than the state this cycle
//   produces. The solver's joint-limit and collision rows bound the motion from the state
//   they were computed from over a horizon dt (the joint-limit task's `dt`); a command applied
//   later than that horizon after its state can carry a joint past its limit however recently
//   it arrived (a solver that stalled, then answered an old state). So the age is counted from
//   the state, not from the arrival (docs/components.md, robot_state).
// A command whose state_seq is 0 answers no state (a teleoperation tool, a test): only the
// timeout applies to it. One that answers a state this process has not published yet comes
// from another run of robot_state (a restart): it is not applied either.
#pragma once

#include <cstdint>

namespace hqp::components {

// What drives the robot; the loop logs each change (never each cycle).
enum class Drive { kWaiting, kTracking, kHold, kRest, kStale };

struct CommandLimits {
  int64_t timeout_ns = 0;        // command_timeout_ms
  uint64_t max_age_states = 0;   // command_max_age_ms in periods of the loop
};

struct CommandFacts {
  bool have = false;             // a command was ever accepted
  bool hold = false;             // mode hold: zero velocity, a live commander
  int64_t since_received_ns = 0; // now - its reception
  uint64_t state_seq = 0;        // the state it answers (0: none)
};

// The number of whole loop periods in `ms` at `rate_hz` (the age limit in states; robot_state
// bounds ms to 1e9 and the rate to 1e5 Hz, so the count fits).
uint64_t periods_in(double ms, double rate_hz);

// The drive of the cycle that produces state `producing_seq` (first state: 1), from `current`.
Drive choose_drive(Drive current, const CommandFacts& cmd, uint64_t producing_seq, const CommandLimits& limits);

// The applied command's age in states (producing_seq - state_seq; 0 when it answers none).
inline uint64_t command_age(uint64_t producing_seq, uint64_t state_seq) {
  return state_seq == 0 || state_seq > producing_seq ? 0 : producing_seq - state_seq;
}

}  // namespace hqp::components
