// The timer probe's loop: one thread sleeping to absolute CLOCK_MONOTONIC deadlines every
// period (clock_nanosleep, as robot_state's loop does) and recording how late it wakes. Used by
// hqp-timer-probe (with no graph running) and by hqp-loop-bench (one thread per CPU beside the
// graph, so that each missed cycle of the graph can be told apart from a stall of the machine:
// a SCHED_FIFO thread above the whole graph that wakes more than half a period late was not
// run by the machine, whatever the graph did). No DDS.
#pragma once

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "miss_events.hpp"

namespace hqp::tools {

struct ProbeRecord {
  std::vector<double> lateness;  // every period's wake-up lateness [s]
  std::vector<Stall> stalls;     // the periods woken more than stall_s late (system clock)
};

inline double systemNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// Runs `periods` periods of `period_s`, or fewer when *stop becomes true (checked every
/// period). A wake-up more than stall_s late is a stall (hqp-timer-probe: half a period, a missed
/// period). `reserve` periods' lateness is preallocated; a longer run may allocate. A stall's
/// times are on the system clock (the graph's stamps): it began at the missed deadline.
inline ProbeRecord probeLoop(double period_s, long periods, double stall_s, int cpu = -1,
                             const std::atomic<bool>* stop = nullptr, long reserve = 0) {
  ProbeRecord rec;
  rec.lateness.reserve(static_cast<std::size_t>(std::max(reserve > 0 ? reserve : periods, 1L)));
  const long step_ns = std::lround(period_s * 1e9);
  timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (long i = 0; i < periods && !(stop && stop->load(std::memory_order_relaxed)); ++i) {
    next.tv_nsec += step_ns;
    while (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double late = std::max(0.0, static_cast<double>(now.tv_sec - next.tv_sec) +
                                          1e-9 * static_cast<double>(now.tv_nsec - next.tv_nsec));
    rec.lateness.push_back(late);
    if (late > stall_s) {
      const double woke = systemNow();
      rec.stalls.push_back({woke - late, woke, cpu});
    }
  }
  return rec;
}

/// Pins the calling thread to `cpu` and gives it SCHED_FIFO `priority`. Returns "" or what was
/// refused and why (the probe then runs anyway, and its report says so).
inline std::string pinAndPrioritise(int cpu, int priority) {
  std::string refused;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (const int e = pthread_setaffinity_np(pthread_self(), sizeof set, &set); e != 0)
    refused += "affinity to CPU " + std::to_string(cpu) + ": " + std::strerror(e);
  sched_param sp{};
  sp.sched_priority = priority;
  if (const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); e != 0)
    refused += (refused.empty() ? "" : "; ") + std::string("SCHED_FIFO ") + std::to_string(priority) + ": " +
               std::strerror(e);
  return refused;
}

}  // namespace hqp::tools
