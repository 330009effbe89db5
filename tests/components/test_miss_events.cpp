// hqp-loop-bench's grouping of missed cycles into events (components/tools/miss_events.hpp).
#include <gtest/gtest.h>

#include "miss_events.hpp"

namespace hqp::tools {
namespace {

TEST(MissEvents, RunsOfMissesCloserThanTheGapAreOneEvent) {
  // Out of order on purpose: the grouping sorts. Two stalls (one with late periods of
  // robot_state, one of unanswered states only) and an isolated miss.
  const std::vector<Miss> misses = {
      {10.004, 0.0},   {10.000, 0.0025}, {10.002, 0.0061}, {30.5, 0.0},
      {47.000, 0.0},   {47.0095, 0.0},   {47.019, 0.0},
  };
  const std::vector<MissEvent> e = groupMisses(misses, 0.01);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_DOUBLE_EQ(e[0].start, 10.000);
  EXPECT_DOUBLE_EQ(e[0].end, 10.004);
  EXPECT_EQ(e[0].misses, 3u);
  EXPECT_DOUBLE_EQ(e[0].longest_period, 0.0061);
  EXPECT_EQ(e[1].misses, 1u);
  EXPECT_DOUBLE_EQ(e[1].longest_period, 0.0);
  // Each miss is within the gap of the one before it: a chain is one event, longer than the gap.
  EXPECT_EQ(e[2].misses, 3u);
  EXPECT_DOUBLE_EQ(e[2].end - e[2].start, 47.019 - 47.000);
}

TEST(MissEvents, TheLargestEventsAreListedInTimeOrder) {
  const std::vector<MissEvent> events = {
      {1.0, 1.0, 1, 0}, {2.0, 2.0, 5, 0}, {3.0, 3.0, 2, 0}, {4.0, 4.0, 5, 0}, {5.0, 5.0, 2, 0}};
  const std::vector<MissEvent> top = largestEvents(events, 3);
  ASSERT_EQ(top.size(), 3u);
  // The two of 5 misses, and of the two of 2 the earlier one, back in time order.
  EXPECT_DOUBLE_EQ(top[0].start, 2.0);
  EXPECT_DOUBLE_EQ(top[1].start, 3.0);
  EXPECT_DOUBLE_EQ(top[2].start, 4.0);
  EXPECT_EQ(largestEvents(events, 12).size(), events.size());
}

TEST(MissEvents, MissesExactlyTheGapApartAreSeparateEvents) {
  const std::vector<MissEvent> e = groupMisses({{1.0, 0.0}, {1.5, 0.0}}, 0.5);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_TRUE(groupMisses({}, 0.01).empty());
}

TEST(MissEvents, AnEventIsTheMachinesWhenAProbeStallOverlapsItsWindow) {
  // An event of two misses at 10.000-10.004 s whose longest late state period was 3 ms: its
  // window is [10.000 - 0.003 - margin, 10.004 + margin], margin 5 ms.
  const MissEvent e{10.000, 10.004, 2, 0.003};
  const double margin = 0.005;
  const std::vector<Stall> stalls = {
      {9.990, 9.991, 1},    // ended before the window (9.992): not this event's
      {9.9915, 9.993, 0},   // overlaps the window's start
      {10.001, 10.0035, 1}, // inside: the longest, 2.5 ms
      {10.0085, 10.010, 0}, // starts just inside its end (10.009)
      {10.0095, 10.011, 1}, // starts after it: not this event's
  };
  const StallMatch m = stallsNear(e, stalls, margin);
  EXPECT_EQ(m.stalls, 3u);
  EXPECT_NEAR(m.longest, 0.0025, 1e-12);
  EXPECT_EQ(m.cpu_mask, 0b11u);
  // The same event with no late period (unanswered states only) does not reach back 3 ms.
  const MissEvent unanswered{10.000, 10.004, 2, 0.0};
  EXPECT_EQ(stallsNear(unanswered, stalls, margin).stalls, 2u);
  // No stall near: the graph's own miss.
  const StallMatch none = stallsNear(e, {{20.0, 20.002, 0}}, margin);
  EXPECT_EQ(none.stalls, 0u);
  EXPECT_EQ(none.cpu_mask, 0u);
  EXPECT_DOUBLE_EQ(none.longest, 0.0);
}

TEST(MissEvents, AStallAccountsForAnEventOnlyWhenAsLongAsRobotStatesLateness) {
  const double T = 0.001, probe = 0.001;
  const MissEvent late{5.0, 5.0, 1, 0.0042};  // robot_state 3.2 ms late
  EXPECT_TRUE(stallAccountsFor(late, {1, 0.0025, 1}, T, probe));    // seen 2.5 ms: began up to 1 ms earlier
  EXPECT_FALSE(stallAccountsFor(late, {1, 0.0021, 1}, T, probe));   // 2.1 + 1 < 3.2
  EXPECT_FALSE(stallAccountsFor(late, {0, 0.0, 0}, T, probe));      // no stall near
  const MissEvent unanswered{5.0, 5.0, 1, 0.0};                     // robot_state on time
  EXPECT_TRUE(stallAccountsFor(unanswered, {1, 0.0003, 1}, T, probe));
  EXPECT_FALSE(stallAccountsFor(unanswered, {0, 0.0, 0}, T, probe));
}

}  // namespace
}  // namespace hqp::tools
