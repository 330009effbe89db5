// Time split of a solve (Result::timings): microseconds since a time point.
#pragma once

#include <chrono>

namespace hqp::detail {

using Clock = std::chrono::steady_clock;

inline double usSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

/// The split of Result::timings, measured only when it is asked for
/// (SolverOptions::time_breakdown): off, neither call reads the clock.
struct SplitTimer {
  bool on = false;
  Clock::time_point start() const { return on ? Clock::now() : Clock::time_point{}; }
  void add(double& total_us, Clock::time_point t0) const {
    if (on) total_us += usSince(t0);
  }
};

}  // namespace hqp::detail
