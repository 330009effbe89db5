// Time split of a solve (Result::timings): microseconds since a time point.
#pragma once

#include <chrono>

namespace hqp::detail {

using Clock = std::chrono::steady_clock;

inline double usSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

}  // namespace hqp::detail
