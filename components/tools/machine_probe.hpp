// hqp-loop-bench's machine probe (--probe-priority): one timer-probe thread per CPU beside the
// graph, at a SCHED_FIFO priority above all of it, so that each missed cycle of the graph can be
// told apart from a stall of the machine (timer_probe.hpp has the loop; miss_events.hpp matches
// its stalls with the graph's missed-cycle events). No DDS.
#pragma once

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "hqp_cli/quantile.hpp"
#include "miss_events.hpp"
#include "timer_probe.hpp"

namespace hqp::tools {

/// "0,1,5": the CPUs of a StallMatch::cpu_mask.
inline std::string cpuList(unsigned mask) {
  std::string s;
  for (int c = 0; c < 32; ++c)
    if (mask & (1u << c)) s += (s.empty() ? "" : ",") + std::to_string(c);
  return s;
}

/// The probe threads, one per CPU this process may run on (CPUs 0-31: StallMatch's mask), from
/// start() to stop(). Their stalls are on the system clock, as the graph's stamps.
class MachineProbe {
 public:
  // Woken every period_s: a stall of the machine of 1.25 period_s or more covers one of its
  // deadlines by period_s / 4 at least, the lateness that counts as a stall.
  MachineProbe(int priority, double period_s, double duration_s)
      : priority_(priority), period_(period_s), stall_(0.25 * period_s) {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0)
      for (int c = 0; c < CPU_SETSIZE && c < 32; ++c)
        if (CPU_ISSET(c, &set)) cpus_.push_back(c);
    records_.resize(cpus_.size());
    refused_.resize(cpus_.size());
    // Every wake-up's lateness is kept; preallocated up to 1e7 (80 MB; 42 min at 4 kHz), beyond
    // that the record grows as it goes.
    reserve_ = std::lround(std::min((duration_s + 5.0) / period_, 1e7));
  }
  void start() {
    for (size_t i = 0; i < cpus_.size(); ++i)
      threads_.emplace_back([this, i] {
        refused_[i] = pinAndPrioritise(cpus_[i], priority_);
        records_[i] = probeLoop(period_, std::numeric_limits<long>::max(), stall_, cpus_[i], &stop_, reserve_);
      });
  }
  void stop() {
    stop_ = true;
    for (std::thread& t : threads_) t.join();
    threads_.clear();
  }
  std::vector<Stall> stalls() const {
    std::vector<Stall> all;
    for (const ProbeRecord& r : records_) all.insert(all.end(), r.stalls.begin(), r.stalls.end());
    return all;
  }
  // One line: where the probes ran, their lateness and stalls; then what was refused.
  void printSummary() const {
    unsigned mask = 0;
    std::vector<double> late;
    std::size_t stalls = 0;
    double longest = 0;
    for (size_t i = 0; i < cpus_.size(); ++i) {
      mask |= 1u << cpus_[i];
      late.insert(late.end(), records_[i].lateness.begin(), records_[i].lateness.end());
      stalls += records_[i].stalls.size();
      for (const Stall& s : records_[i].stalls) longest = std::max(longest, s.end - s.begin);
    }
    const cli::Summary l = cli::summarize(std::move(late));
    std::printf("  machine probe (SCHED_FIFO %d, a thread on each of CPUs %s woken every %.0f us, %zu wake-ups): lateness "
                "median %.1f us, p99 %.1f us, max %.1f us; %zu stall(s) (woken > %.0f us late), longest %.2f ms\n",
                priority_, cpuList(mask).c_str(), period_ * 1e6, l.n, l.median * 1e6, l.p99 * 1e6, l.max * 1e6, stalls,
                stall_ * 1e6, longest * 1e3);
    for (size_t i = 0; i < cpus_.size(); ++i)
      if (!refused_[i].empty())
        std::printf("  machine probe, CPU %d: NOT set as asked (%s): its stalls do not stand for the machine's\n",
                    cpus_[i], refused_[i].c_str());
  }

 private:
  int priority_;
  double period_, stall_;  // the probe's period; a wake-up later than stall_ is a stall
  long reserve_ = 0;
  std::vector<int> cpus_;
  std::vector<ProbeRecord> records_;
  std::vector<std::string> refused_;
  std::vector<std::thread> threads_;
  std::atomic<bool> stop_{false};
};

}  // namespace hqp::tools
