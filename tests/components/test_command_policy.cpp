// robot_state's choice of the applied velocity (components/robot_state/command_policy.hpp),
// without DDS or a clock: the command timeout counts from the reception, the age limit from
// the state the command answers.
#include <gtest/gtest.h>

#include "command_policy.hpp"

namespace {

using hqp::components::choose_drive;
using hqp::components::command_age;
using hqp::components::CommandFacts;
using hqp::components::CommandLimits;
using hqp::components::Drive;
using hqp::components::periods_in;

constexpr int64_t kMs = 1000000;

CommandLimits limits_1khz() {
  CommandLimits l;
  l.timeout_ns = 20 * kMs;
  l.max_age_states = periods_in(20.0, 1000.0);
  return l;
}

CommandFacts tracking(uint64_t state_seq, int64_t since_received_ns = 1 * kMs) {
  CommandFacts c;
  c.have = true;
  c.state_seq = state_seq;
  c.since_received_ns = since_received_ns;
  return c;
}

TEST(CommandPolicy, AgeLimitInWholePeriods) {
  EXPECT_EQ(periods_in(20.0, 1000.0), 20u);
  EXPECT_EQ(periods_in(20.0, 500.0), 10u);
  EXPECT_EQ(periods_in(2.5, 1000.0), 2u);
  EXPECT_EQ(periods_in(1.0, 1000.0), 1u);
  EXPECT_EQ(periods_in(1e9, 1e5), 100000000000u);  // the largest limit robot_state takes
}

TEST(CommandPolicy, NoCommandKeepsTheCurrentDrive) {
  const CommandFacts none;
  EXPECT_EQ(choose_drive(Drive::kWaiting, none, 5, limits_1khz()), Drive::kWaiting);
}

TEST(CommandPolicy, TracksWhileTheAnsweredStateIsWithinTheLimit) {
  const CommandLimits l = limits_1khz();
  // The cycle producing state 1020 applies a command answering state 1000: 20 states, the limit.
  EXPECT_EQ(choose_drive(Drive::kWaiting, tracking(1000), 1001, l), Drive::kTracking);
  EXPECT_EQ(choose_drive(Drive::kTracking, tracking(1000), 1020, l), Drive::kTracking);
  EXPECT_EQ(command_age(1020, 1000), 20u);
}

TEST(CommandPolicy, AnOldStateIsNotAppliedHoweverRecentTheArrival) {
  const CommandLimits l = limits_1khz();
  EXPECT_EQ(choose_drive(Drive::kTracking, tracking(1000, 0), 1021, l), Drive::kStale);
  EXPECT_EQ(choose_drive(Drive::kWaiting, tracking(3, 0), 5000, l), Drive::kStale);
  // A newer command (answering a recent state) tracks again.
  EXPECT_EQ(choose_drive(Drive::kStale, tracking(5000), 5001, l), Drive::kTracking);
}

TEST(CommandPolicy, AStateNotPublishedYetIsAnotherRunsCommand) {
  const CommandLimits l = limits_1khz();
  // After a restart of robot_state, a command answering the previous run's state 90000.
  EXPECT_EQ(choose_drive(Drive::kWaiting, tracking(90000), 12, l), Drive::kStale);
  EXPECT_EQ(choose_drive(Drive::kWaiting, tracking(12), 12, l), Drive::kStale);
  EXPECT_EQ(command_age(12, 90000), 0u);
}

TEST(CommandPolicy, ACommandAnsweringNoStateHasOnlyTheTimeout) {
  const CommandLimits l = limits_1khz();
  EXPECT_EQ(choose_drive(Drive::kWaiting, tracking(0, 19 * kMs), 100000, l), Drive::kTracking);
  EXPECT_EQ(choose_drive(Drive::kTracking, tracking(0, 21 * kMs), 100000, l), Drive::kRest);
  EXPECT_EQ(command_age(100000, 0), 0u);
}

TEST(CommandPolicy, TimeoutAndHold) {
  const CommandLimits l = limits_1khz();
  // The timeout comes first: a late command is a lost commander, whatever state it answers.
  EXPECT_EQ(choose_drive(Drive::kTracking, tracking(1000, 21 * kMs), 1001, l), Drive::kRest);
  CommandFacts hold = tracking(0);
  hold.hold = true;
  EXPECT_EQ(choose_drive(Drive::kTracking, hold, 1001, l), Drive::kHold);
  hold.state_seq = 3;  // a hold answering an old state is still a hold (zero velocity)
  EXPECT_EQ(choose_drive(Drive::kTracking, hold, 1001, l), Drive::kHold);
  hold.since_received_ns = 21 * kMs;
  EXPECT_EQ(choose_drive(Drive::kHold, hold, 1001, l), Drive::kRest);
}

}  // namespace
