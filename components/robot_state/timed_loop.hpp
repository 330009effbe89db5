// A periodic loop on absolute deadlines (CLOCK_MONOTONIC, clock_nanosleep TIMER_ABSTIME): the
// period does not drift with the work time. A cycle whose work ends after the next deadline
// misses it; the loop then runs the next cycle at once and skips the other missed slots
// instead of bursting to catch up.
#pragma once

#include <cstdint>
#include <ctime>

namespace hqp::components {

class TimedLoop {
 public:
  explicit TimedLoop(int64_t period_ns);

  // Sleeps until the next deadline. Returns the deadlines missed by the cycle that just ended
  // (0 when it ended in time).
  uint64_t wait_next();

  uint64_t cycles() const { return cycles_; }
  uint64_t missed() const { return missed_; }
  int64_t period_ns() const { return period_ns_; }

 private:
  int64_t period_ns_;
  timespec next_{};
  uint64_t cycles_ = 0, missed_ = 0;
};

int64_t monotonic_ns();

}  // namespace hqp::components
