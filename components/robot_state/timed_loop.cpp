#include "timed_loop.hpp"

#include <cerrno>
#include <stdexcept>

namespace hqp::components {
namespace {

constexpr int64_t kNsPerS = 1000000000;

int64_t to_ns(const timespec& t) { return t.tv_sec * kNsPerS + t.tv_nsec; }
timespec from_ns(int64_t ns) { return timespec{static_cast<time_t>(ns / kNsPerS), static_cast<long>(ns % kNsPerS)}; }

}  // namespace

int64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return to_ns(t);
}

TimedLoop::TimedLoop(int64_t period_ns) : period_ns_(period_ns) {
  if (period_ns <= 0) throw std::invalid_argument("loop period must be > 0");
  next_ = from_ns(monotonic_ns());
}

uint64_t TimedLoop::wait_next() {
  ++cycles_;
  int64_t next = to_ns(next_) + period_ns_;
  const int64_t now = monotonic_ns();
  uint64_t missed = 0;
  if (now > next) {
    // Deadlines next, next + P, ... up to now have passed: run the next cycle now, aligned on
    // the last of them.
    missed = static_cast<uint64_t>((now - next) / period_ns_) + 1;
    next += static_cast<int64_t>(missed - 1) * period_ns_;
    missed_ += missed;
  }
  next_ = from_ns(next);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr) == EINTR) {
    // A signal (SIGINT handler) interrupted the sleep: resume it; the caller checks shutdown.
  }
  return missed;
}

}  // namespace hqp::components
