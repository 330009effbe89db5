// Timing counters of the solver's control cycle: fixed 1-us histograms per phase (sized once at
// start, so recording a cycle neither allocates nor logs), summarised in one log line at exit
// (median / p99 / max per phase). The thread CPU time next to the wall time of a cycle tells
// work from waiting for a CPU (preemption).
#pragma once

#include <time.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hqp_dds/histogram.hpp"

namespace hqp::solver_node {

class CycleTiming {
 public:
  // kBlockLag is not a time: the states between a used block's state and the cycle's state
  // (state.seq - block.state_seq), one entry per used external block.
  enum Phase { kStateAge, kSelect, kAssemble, kSolve, kCommand, kDiagnostics, kCycle, kCpu, kBlockLag, kCount };

  CycleTiming() {
    for (auto& h : hist_) h.assign(kBuckets + 1, 0);  // the last bucket: >= kBuckets us
  }

  static double monotonicUs() { return clockUs(CLOCK_MONOTONIC); }
  static double threadCpuUs() { return clockUs(CLOCK_THREAD_CPUTIME_ID); }

  void add(Phase p, double us) {
    const double c = std::max(0.0, us);
    const std::size_t b = c >= kBuckets ? kBuckets : static_cast<std::size_t>(c);
    ++hist_[p][b];
    max_[p] = std::max(max_[p], c);
    ++count_[p];
  }
  std::uint64_t cycles() const { return count_[kCycle]; }

  // "phase median/p99/max, ..." in us.
  std::string summary() const {
    static const char* names[kCount] = {"state age at take", "block select", "assemble (FK + task rows + blocks)",
                                        "HQP solve",         "command publish", "diagnostics publish",
                                        "cycle wall",        "cycle thread CPU", "used block lag [states]"};
    std::string out;
    char buf[160];
    for (int p = 0; p < kCount; ++p) {
      if (count_[p] == 0) continue;
      std::snprintf(buf, sizeof buf, "%s%s %.0f/%.0f/%.0f", out.empty() ? "" : ", ", names[p], quantile(p, 0.5),
                    quantile(p, 0.99), max_[p]);
      out += buf;
    }
    return out;
  }

 private:
  static constexpr std::size_t kBuckets = 100000;  // 1 us buckets up to 100 ms

  static double clockUs(clockid_t id) {
    timespec t{};
    clock_gettime(id, &t);
    return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
  }
  // Upper edge of the bucket holding the q-quantile (1 us resolution).
  double quantile(int p, double q) const {
    const std::size_t b = stats::quantileBucket(hist_[p].data(), hist_[p].size(), count_[p], q);
    return std::min(max_[p], static_cast<double>(b + 1));
  }

  std::array<std::vector<std::uint32_t>, kCount> hist_;
  std::array<double, kCount> max_{};
  std::array<std::uint64_t, kCount> count_{};
};

}  // namespace hqp::solver_node
