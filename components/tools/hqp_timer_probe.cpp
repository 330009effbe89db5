// hqp-timer-probe: what the machine itself gives a periodic real-time thread, with no graph
// running. One thread sleeps to absolute deadlines every --period-us (clock_nanosleep on
// CLOCK_MONOTONIC, as robot_state's loop does) for --duration seconds, and counts how late it
// wakes. On a virtual machine whose vCPUs are descheduled by the host, even this empty loop
// misses periods: those misses are the floor under any "no missed cycle" figure of the graph
// (launch_scripts/bench_loop.sh runs this first). No DDS participant is created.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli_args.hpp"
#include "hqp_cli/parse.hpp"
#include "hqp_cli/quantile.hpp"
#include "hqp_dds/log.hpp"
#include "hqp_dds/realtime.hpp"
#include "miss_events.hpp"
#include "timer_probe.hpp"

namespace hqp::tools {
namespace {

const char* kUsage =
    "usage: hqp-timer-probe [--duration S] [--period-us P] [--rt-priority N] [--mlockall]\n"
    "  --duration S    how long to probe (default 10)\n"
    "  --period-us P   the period (default 1000: a 1 kHz control loop)\n"
    "Prints the wake-up lateness of an empty periodic loop (median, p99, max) and the periods it\n"
    "missed (woken more than half a period late), grouped into events as hqp-loop-bench does\n"
    "(the 12 largest listed).\n"
    "Run it pinned (taskset -c N) and with the priority of the loop it stands for.\n"
    "Exit 0, 2 on bad arguments.\n\n";

}  // namespace

int run(int argc, char** argv) {
  log::set_program("hqp-timer-probe");
  double duration_s = 10, period_us = 1000;
  dds::RealtimeOptions realtime;
  try {
    std::vector<std::string> rest(argv + 1, argv + argc);
    realtime = dds::parse_realtime_flags(rest);
    CliArgs args(rest);
    if (args.flag("--help", "-h")) {
      std::printf("%s%s", kUsage, dds::realtime_flags_help());
      return 0;
    }
    duration_s = args.number("--duration", duration_s);
    period_us = args.number("--period-us", period_us);
    if (!args.positionals().empty()) throw std::invalid_argument("unexpected argument " + args.positionals()[0]);
    hqp::cli::require_in("--duration", duration_s, hqp::cli::above(0, 1e6), "s");
    hqp::cli::require_in("--period-us", period_us, hqp::cli::within(50, 1e6), "us");
    // Every period's lateness is kept (8 bytes each): at most 1e7 of them (80 MB; 2.8 h at 1 kHz).
    if (const double n = duration_s / (period_us * 1e-6); n > 1e7) {
      char got[32];
      std::snprintf(got, sizeof got, "%g", n);
      throw std::invalid_argument(std::string("--duration / --period-us: at most 1e7 periods, got ") + got);
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hqp-timer-probe: %s (see --help)\n", e.what());
    return 2;
  }
  dds::apply_realtime(realtime);  // logs whether it was set
  const double T = period_us * 1e-6;
  const long periods = std::max(1L, std::lround(duration_s / T));
  const double start = systemNow();
  ProbeRecord rec = probeLoop(T, periods, 0.5 * T);
  std::vector<Miss> misses;
  for (const Stall& s : rec.stalls) misses.push_back({s.end - start, T + (s.end - s.begin)});
  const cli::Summary late = cli::summarize(std::move(rec.lateness));
  const std::vector<MissEvent> events = groupMisses(misses, kMissEventGap * T);
  std::printf("hqp-timer-probe: %ld periods of %.0f us: wake-up lateness median %.1f us, p99 %.1f us, max %.1f us; "
              "%zu period(s) missed (> T/2 late) in %zu event(s)\n",
              periods, period_us, late.median * 1e6, late.p99 * 1e6, late.max * 1e6, misses.size(), events.size());
  for (const MissEvent& e : largestEvents(events, kListedMissEvents)) {
    std::printf("  at %7.3f s: %zu missed over %.1f ms, woken up to %.2f ms late\n", e.start, e.misses,
                (e.end - e.start) * 1e3, (e.longest_period - T) * 1e3);
  }
  return 0;
}

}  // namespace hqp::tools

int main(int argc, char** argv) { return hqp::tools::run(argc, argv); }
