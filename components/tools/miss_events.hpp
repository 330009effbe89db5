// hqp-loop-bench's missed cycles grouped into events. One stall of the graph, or of the machine
// under it, shows as a run of unanswered states and late state periods within a few periods;
// counted one by one they do not say whether a minute had one stall or thirty. An event is a
// run of misses each less than `gap` seconds after the previous one.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace hqp::tools {

/// The tools' grouping and report: misses less than this many periods apart are one event (one
/// stall), and at most this many events are listed.
constexpr double kMissEventGap = 10;
constexpr std::size_t kListedMissEvents = 12;

struct Miss {
  double t = 0;             // state stamp [s]: the unanswered state's, or the late period's end
  double late_period = 0;   // > 0: a late state period of that length [s] (robot_state itself late)
};

struct MissEvent {
  double start = 0, end = 0;     // first and last miss [s]
  std::size_t misses = 0;
  double longest_period = 0;     // the longest late state period in it [s], 0 when none
};

// Sorts the misses by time and groups them; gap > 0.
inline std::vector<MissEvent> groupMisses(std::vector<Miss> misses, double gap) {
  std::sort(misses.begin(), misses.end(), [](const Miss& a, const Miss& b) { return a.t < b.t; });
  std::vector<MissEvent> events;
  for (const Miss& m : misses) {
    if (events.empty() || m.t - events.back().end >= gap) events.push_back({m.t, m.t, 0, 0});
    MissEvent& e = events.back();
    e.end = m.t;
    ++e.misses;
    e.longest_period = std::max(e.longest_period, m.late_period);
  }
  return events;
}

/// A stall of the machine seen by a timer probe (timer_probe.hpp): a SCHED_FIFO thread above the
/// whole graph that should have woken at `begin` woke at `end`, later than the probe's stall
/// threshold (hqp-timer-probe: half its period; hqp-loop-bench's machine probe: a quarter).
struct Stall {
  double begin = 0, end = 0;  // [s], on the events' clock
  int cpu = -1;               // the probe thread's CPU
};

/// The probe's stalls that overlap a missed-cycle event: what the machine did meanwhile.
struct StallMatch {
  std::size_t stalls = 0;
  double longest = 0;      // the longest of them [s]
  unsigned cpu_mask = 0;   // bit c: CPU c's probe stalled (CPUs 0-31)
};

// The stalls overlapping [e.start - e.longest_period - margin, e.end + margin]. A late state period
// ends at the miss's time, so the window reaches back over it; the margin covers the periods a
// stall delays after it has ended (a state stamped just before the stall and answered after it).
inline StallMatch stallsNear(const MissEvent& e, const std::vector<Stall>& stalls, double margin) {
  StallMatch m;
  const double from = e.start - e.longest_period - margin, to = e.end + margin;
  for (const Stall& s : stalls) {
    if (s.end < from || s.begin > to) continue;
    ++m.stalls;
    m.longest = std::max(m.longest, s.end - s.begin);
    if (s.cpu >= 0 && s.cpu < 32) m.cpu_mask |= 1u << s.cpu;
  }
  return m;
}

// Whether the probe's stalls account for the event: one overlaps it and, when robot_state was late
// in it, the longest stall is as long as robot_state's lateness (its longest period - T) within
// the probe's period (a probe wakes up to one period after a stall began, so it sees at least
// the stall's length minus one period). An 85 ms run of misses with a 0.5 ms stall in it is not
// the machine's.
inline bool stallAccountsFor(const MissEvent& e, const StallMatch& m, double T, double probe_period) {
  if (m.stalls == 0) return false;
  return e.longest_period <= 0 || m.longest + probe_period >= e.longest_period - T;
}

// The `count` events with the most misses (the earlier one first among equals), in time order:
// what a report lists when there are too many to print them all.
inline std::vector<MissEvent> largestEvents(std::vector<MissEvent> events, std::size_t count) {
  std::stable_sort(events.begin(), events.end(),
                   [](const MissEvent& a, const MissEvent& b) { return a.misses > b.misses; });
  events.resize(std::min(events.size(), count));
  std::sort(events.begin(), events.end(), [](const MissEvent& a, const MissEvent& b) { return a.start < b.start; });
  return events;
}

}  // namespace hqp::tools
