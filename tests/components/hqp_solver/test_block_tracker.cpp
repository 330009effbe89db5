// Timing and validation rules of external blocks (BlockTracker), without DDS.
#include <gtest/gtest.h>

#include <cmath>

#include "hqp_controller/block_tracker.hpp"
#include "talos_fixture.hpp"

namespace {

using hqp::controller::BlockTracker;
using hqp::controller::Controller;
using hqp::controller::ExternalBlock;
using hqp::controller::TimingMode;

const char* kLevels = R"([
  {"name": "limits", "tasks": [{"name": "jl", "type": "joint_limits"}]},
  {"name": "collision", "tasks": [{"name": "self_collision", "type": "external", "required": true, "deadline_ms": 20}]},
  {"name": "probe_level", "tasks": [{"name": "probe", "type": "external", "deadline_ms": 20}]},
  {"name": "rest", "tasks": [{"name": "v", "type": "velocity"}]}
])";

ExternalBlock block(const std::string& id, int n, std::uint64_t seq, int rows = 2) {
  ExternalBlock b;
  b.id = id;
  b.state_seq = seq;
  b.rows = rows;
  b.cols = n;
  b.J.assign(static_cast<size_t>(rows * n), 0.0);
  for (int r = 0; r < rows; ++r) {
    b.J[static_cast<size_t>(r * n + 6 + r)] = 1.0;
    b.lb.push_back(-1.0);
    b.ub.push_back(1.0);
  }
  return b;
}

struct Fixture : ::testing::Test {
  Controller controller{hqp::test::talosConfig(kLevels)};
  std::vector<std::string> logs;
  BlockTracker tracker{controller, [this](bool, const std::string& l) { logs.push_back(l); }};
  BlockTracker::Cycle cycle;
  int n() const { return controller.nv(); }
  int count(const std::string& what) const {
    int k = 0;
    for (const auto& l : logs) k += l.find(what) != std::string::npos;
    return k;
  }
};

TEST_F(Fixture, BadBlocksAreRejectedWithAReasonLoggedOncePerKind) {
  ExternalBlock good = block("probe", n(), 1);
  EXPECT_EQ(tracker.offer(good, 0.0), "");
  ExternalBlock nan = block("probe", n(), 2);
  nan.J[3] = std::nan("");
  EXPECT_NE(tracker.offer(nan, 0.001).find("non-finite J"), std::string::npos);
  ExternalBlock nan2 = block("probe", n(), 3);
  nan2.J[5] = std::nan("");
  tracker.offer(nan2, 0.002);
  EXPECT_EQ(count("non-finite J"), 1) << "logged once per kind of rejection";
  tracker.select(0.003, TimingMode::kLatest, 3, cycle);
  ASSERT_EQ(cycle.rejected.size(), 1u);
  EXPECT_EQ(cycle.rejected[0].rfind("probe: non-finite J", 0), 0u) << cycle.rejected[0];
  EXPECT_EQ(cycle.input.slots[1], nullptr) << "a rejected block replaces the previous good one";

  ExternalBlock cols = block("probe", n(), 4);
  cols.cols = n() - 1;
  EXPECT_NE(tracker.offer(cols, 0.004).find("wrong column count"), std::string::npos);
  ExternalBlock crossed = block("probe", n(), 5);
  crossed.lb[1] = 2.0;
  EXPECT_NE(tracker.offer(crossed, 0.005).find("lb > ub: row 1"), std::string::npos);
  ExternalBlock ok = block("probe", n(), 6);
  EXPECT_EQ(tracker.offer(ok, 0.006), "");
  tracker.select(0.007, TimingMode::kLatest, 6, cycle);
  EXPECT_TRUE(cycle.rejected.empty());
  ASSERT_NE(cycle.input.slots[1], nullptr);
  EXPECT_EQ(cycle.input.slots[1]->state_seq, 6u);
}

// A producer that puts a counter in its id (a new unlisted id per sample) logged one line per
// sample and grew the set of logged rejections without bound: the log stops at 256 kinds, with
// one line that says so, while each cycle still lists the rejections.
TEST_F(Fixture, RejectionLogIsBoundedForIdsThatNeverRepeat) {
  for (int i = 0; i < 1000; ++i) {
    ExternalBlock b = block("stranger_" + std::to_string(i), n(), 1);
    b.level = 0;
    EXPECT_NE(tracker.offer(b, 0.001 * i).find("not in the stack"), std::string::npos);
  }
  EXPECT_EQ(count("' rejected: "), 256);
  EXPECT_EQ(count("further ones are not logged"), 1);
  EXPECT_EQ(logs.size(), 257u);
  tracker.select(1.0, TimingMode::kLatest, 1, cycle);
  EXPECT_FALSE(cycle.rejected.empty()) << "the newest rejections stay in the diagnostics";
  EXPECT_LE(cycle.rejected.size(), 25u) << "rejected unlisted ids are forgotten after the block deadline (20 ms)";
}

TEST_F(Fixture, TheStackDecidesTheLevel) {
  ExternalBlock wrong = block("self_collision", n(), 1);
  wrong.level_name = "rest";
  EXPECT_NE(tracker.offer(wrong, 0).find("published level 'rest' but the stack places 'self_collision' at level 'collision'"),
            std::string::npos);
  ExternalBlock right = block("self_collision", n(), 2);
  right.level = 1;  // index of "collision"
  EXPECT_EQ(tracker.offer(right, 0), "");
  ExternalBlock unlisted = block("stranger", n(), 2);
  unlisted.level = 0;
  EXPECT_NE(tracker.offer(unlisted, 0).find("not in the stack"), std::string::npos);

  Controller open(hqp::test::talosConfig(kLevels, R"("unlisted_blocks": "as_published",)"));
  BlockTracker t2(open);
  EXPECT_EQ(t2.offer(unlisted, 0), "");
  ExternalBlock nowhere = block("nowhere", n(), 2);
  EXPECT_NE(t2.offer(nowhere, 0).find("names no level"), std::string::npos);
  t2.select(0.001, TimingMode::kLatest, 2, cycle);
  ASSERT_EQ(cycle.input.extras.size(), 1u);
  EXPECT_EQ(cycle.input.extras[0].first, 0);
  cycle.input.slots = {nullptr, nullptr};
  EXPECT_EQ(open.assemble(cycle.input).levels[0].rows(), open.nv() - 6 + 2) << "joint limits + the published rows";
}

TEST_F(Fixture, LatestModeCountsABlocksAgeFromTheStateItWasComputedFrom) {
  // Received just now, but computed from a state 5 control periods (25 ms at this stack's
  // 5 ms) before the current one: stale, although its arrival is fresh.
  ASSERT_DOUBLE_EQ(controller.config().control_period, 0.005);
  ExternalBlock old = block("self_collision", n(), 100);
  tracker.offer(old, 2.000);
  tracker.select(2.001, TimingMode::kLatest, 103, cycle);  // 3 states = 15 ms: within the 20 ms deadline
  EXPECT_FALSE(cycle.hold) << cycle.hold_reason;
  EXPECT_NE(cycle.input.slots[0], nullptr);
  tracker.select(2.002, TimingMode::kLatest, 105, cycle);
  EXPECT_TRUE(cycle.hold);
  EXPECT_NE(cycle.hold_reason.find("stale (computed from state 100, 5 states = 25.0 ms before this one > 20.0 ms)"),
            std::string::npos)
      << cycle.hold_reason;
  EXPECT_EQ(cycle.input.slots[0], nullptr);
}

TEST_F(Fixture, LatestModeHoldsWhenARequiredBlockIsStaleAndResumes) {
  ExternalBlock b = block("self_collision", n(), 1);
  tracker.offer(b, 1.000);
  tracker.select(1.010, TimingMode::kLatest, 1, cycle);
  EXPECT_FALSE(cycle.hold);
  EXPECT_NE(cycle.input.slots[0], nullptr);
  tracker.select(1.025, TimingMode::kLatest, 2, cycle);  // 25 ms > 20 ms
  EXPECT_TRUE(cycle.hold);
  EXPECT_NE(cycle.hold_reason.find("self_collision: stale (25.0 ms > 20.0 ms)"), std::string::npos) << cycle.hold_reason;
  EXPECT_EQ(cycle.input.slots[0], nullptr);
  tracker.select(1.030, TimingMode::kLatest, 3, cycle);
  EXPECT_EQ(count("self_collision' unusable (stale"), 1) << "logged once, not every cycle";
  ExternalBlock again = block("self_collision", n(), 3);
  tracker.offer(again, 1.031);
  tracker.select(1.032, TimingMode::kLatest, 3, cycle);
  EXPECT_FALSE(cycle.hold);
  EXPECT_EQ(count("usable again"), 1);
  tracker.producerLost({"self_collision"});
  tracker.select(1.033, TimingMode::kLatest, 4, cycle);
  EXPECT_TRUE(cycle.hold);
  EXPECT_NE(cycle.hold_reason.find("producer lost"), std::string::npos);
}

TEST_F(Fixture, SynchronousModeWaitsForTheBlocksOfTheCurrentState) {
  EXPECT_FALSE(tracker.readyFor(5));
  ExternalBlock c = block("self_collision", n(), 5);
  tracker.offer(c, 0);
  EXPECT_FALSE(tracker.readyFor(5)) << "probe missing";
  ExternalBlock p = block("probe", n(), 4);
  tracker.offer(p, 0);
  EXPECT_FALSE(tracker.readyFor(5)) << "probe is from state 4";
  ExternalBlock p5 = block("probe", n(), 5);
  p5.ub[0] = std::nan("");
  tracker.offer(p5, 0);
  EXPECT_TRUE(tracker.readyFor(5)) << "a rejected sample for state 5 also ends the wait";
  tracker.select(10.0, TimingMode::kSynchronous, 5, cycle);  // age does not matter here
  EXPECT_NE(cycle.input.slots[0], nullptr);
  EXPECT_EQ(cycle.input.slots[1], nullptr);
  EXPECT_FALSE(cycle.hold);
  tracker.select(10.0, TimingMode::kSynchronous, 6, cycle);
  EXPECT_TRUE(cycle.hold);
  EXPECT_NE(cycle.hold_reason.find("no block for state 6"), std::string::npos);
}

}  // namespace
