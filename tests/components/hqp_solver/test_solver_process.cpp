// The hqp_solver process against a fake robot (this test): the test publishes RobotState
// samples of TALOS, integrates the commands it gets back, and checks that every command answers
// its state (state_seq), that corrupted blocks (NaN, wrong column count, lb > ub) are rejected,
// logged once and reported in the diagnostics while commands keep flowing, that a missing
// required block gives hold commands until it is back, and that a state with a NaN joint
// position is answered by a hold whose diagnostics name the joint.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "child_process.hpp"
#include "component_support.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "hqp/result.hpp"
#include "hqp/geometry/srdf.hpp"
#include "hqp_dds/endpoints.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/stamp.hpp"
#include "hqp_dds/topics.hpp"

namespace {

using namespace std::chrono_literals;
using hqp::test::Collector;

struct FakeRobot {
  hqp::geometry::Model model = hqp::geometry::loadModel(HQP_TALOS_URDF, {true, "root_joint"});
  Eigen::VectorXd q;
  std::vector<std::string> names;
  FakeRobot() {
    const auto srdf = hqp::geometry::loadSrdf(std::string(HQP_TALOS_URDF).replace(
        std::string(HQP_TALOS_URDF).rfind("talos_reduced.urdf"), 18, "talos.srdf"));
    q = hqp::geometry::groupStateConfiguration(model, srdf, "half_sitting");
    for (const auto& j : model.joints)
      if (j.type != hqp::geometry::JointType::kFreeFlyer) names.push_back(j.name);
  }
  hqp::msg::RobotState state(std::uint64_t seq) const {
    hqp::msg::RobotState s;
    s.header().stamp(hqp::dds::now_stamp());
    s.seq(seq);
    s.name(names);
    for (size_t i = 1; i < model.joints.size(); ++i) s.position().push_back(q[model.joints[i].idx_q]);
    s.velocity().assign(names.size(), 0.0);
    s.has_free_flyer(true);
    s.base_pose().position().x(q[0]);
    s.base_pose().position().y(q[1]);
    s.base_pose().position().z(q[2]);
    s.base_pose().orientation().x(q[3]);
    s.base_pose().orientation().y(q[4]);
    s.base_pose().orientation().z(q[5]);
    s.base_pose().orientation().w(q[6]);
    return s;
  }
  // Wire order = model order here (names above), base twist first.
  void apply(const hqp::msg::JointVelocityCommand& c, double dt) {
    Eigen::VectorXd v(model.nv);
    const auto& t = c.base_twist();
    v.head<6>() << t.linear().x(), t.linear().y(), t.linear().z(), t.angular().x(), t.angular().y(), t.angular().z();
    for (size_t i = 0; i < c.velocity().size(); ++i) v[6 + static_cast<long>(i)] = c.velocity()[i];
    hqp::geometry::integrate(model, q, v, dt, q);
  }
};

hqp::msg::ConstraintBlock block(const std::string& id, std::uint64_t seq, int n) {
  hqp::msg::ConstraintBlock b;
  b.id(id);
  b.state_seq(seq);
  b.level(-1);
  b.rows(2);
  b.cols(static_cast<uint32_t>(n));
  b.J().assign(static_cast<size_t>(2 * n), 0.0);
  b.J()[6 + 10] = 1.0;          // row 0: a joint velocity
  b.J()[static_cast<size_t>(n) + 6 + 11] = 1.0;
  b.lb({-10.0, -10.0});
  b.ub({10.0, 10.0});
  b.row_names({id + "_a", id + "_b"});
  return b;
}

template <class Msg>
std::optional<Msg> find_seq(const std::vector<Msg>& v, std::uint64_t seq) {
  for (const Msg& m : v)
    if (m.state_seq() == seq) return m;
  return std::nullopt;
}

TEST(SolverProcess, AnswersEveryStateAndRejectsBadBlocks) {
  hqp::dds::DdsOptions opts = hqp::dds::options_from_env();
  opts.domain_id = 91;
  opts.ns = hqp::test::unique_namespace("hqp_solver");
  const std::string dir = hqp::test::make_temp_dir("hqp_solver_process");
  const std::string log = dir + "/hqp_solver.log";
  FakeRobot robot;
  const int n = robot.model.nv;

  Collector<hqp::msg::JointVelocityCommand> commands;
  Collector<hqp::msg::SolverDiagnostics> diagnostics;
  int warmup_holds = 0, warmup_resumes = 0;
  {
    hqp::test::ChildProcess solver(hqp::test::with_log(
        {HQP_SOLVER_EXE, "--stack", HQP_SOLVER_TEST_STACK, "--domain", std::to_string(opts.domain_id),
         "--namespace", opts.ns},
        log));
    hqp::dds::Participant p(opts, "hqp_solver_process_test");
    hqp::dds::Writer<hqp::msg::RobotState> states(p, p.topic_name(hqp::dds::topics::robot_state),
                                                  hqp::dds::stream_writer_qos());
    hqp::dds::Writer<hqp::msg::ConstraintBlock> blocks(p, p.topic_name(hqp::dds::topics::constraint_blocks),
                                                       hqp::dds::stream_writer_qos());
    hqp::dds::Reader<hqp::msg::JointVelocityCommand> cmd_reader(
        p, p.topic_name(hqp::dds::topics::joint_velocity_command), hqp::dds::stream_reader_qos(hqp::dds::kUntimed),
        &commands);
    hqp::dds::Reader<hqp::msg::SolverDiagnostics> diag_reader(
        p, p.topic_name(hqp::dds::topics::solver_diagnostics), hqp::dds::stream_reader_qos(hqp::dds::kUntimed),
        &diagnostics);
    ASSERT_TRUE(states.wait_for_matched(1, 15s)) << "hqp_solver did not subscribe; log " << log;
    ASSERT_TRUE(blocks.wait_for_matched(1, 10s));
    ASSERT_TRUE(cmd_reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(diag_reader.wait_for_matched(1, 10s));

    // probe content per state: good, then each kind of corruption for 3 states, then good again.
    auto probe = [&](std::uint64_t seq) {
      hqp::msg::ConstraintBlock b = block("probe", seq, n);
      if (seq >= 5 && seq <= 7) b.J()[7] = std::nan("");
      if (seq >= 8 && seq <= 10) {
        b.cols(static_cast<uint32_t>(n - 1));
        b.J().resize(static_cast<size_t>(2 * (n - 1)));
      }
      if (seq >= 11 && seq <= 13) b.lb()[1] = 20.0;
      return b;
    };
    // Warm-up, state 0: the waits above see the test's writers match the solver's readers,
    // and the solver's readers may match the test's writers later (discovery is two-sided).
    // A state that arrives before its blocks can is answered by a hold (ctest -j2, once in
    // six runs: "block 'guard' unusable (no block received yet)" at state 1). The sequence
    // starts once state 0 with its blocks is answered by a tracking command; the log's lines
    // up to then are not counted below.
    auto tracks_state0 = [](const auto& v) {
      return std::any_of(v.begin(), v.end(), [](const auto& c) { return c.state_seq() == 0 && c.mode() == hqp::msg::kTrack; });
    };
    bool warm = false;
    for (int attempt = 0; attempt < 10 && !warm; ++attempt) {
      blocks.write(block("guard", 0, n));
      blocks.write(block("probe", 0, n));
      states.write(robot.state(0));
      warm = commands.wait(tracks_state0, 1s);
    }
    ASSERT_TRUE(warm) << "no tracking command for state 0; log " << log;
    warmup_holds = hqp::test::count_lines_with(log, "command: hold");
    warmup_resumes = hqp::test::count_lines_with(log, "command: tracking again");

    const std::uint64_t last = 28;  // guard withheld for states 18-20, a NaN joint in states 25-27
    for (std::uint64_t seq = 1; seq <= last; ++seq) {
      // Best effort: a sample sent before the solver's reader has matched this writer (the
      // writer side matches first) or dropped on the way is sent again after a 1 s wait.
      bool answered = false;
      for (int attempt = 0; attempt < 5 && !answered; ++attempt) {
        if (seq < 18 || seq > 20) blocks.write(block("guard", seq, n));
        blocks.write(probe(seq));
        hqp::msg::RobotState s = robot.state(seq);
        if (seq >= 25 && seq <= 27) s.position()[3] = std::nan("");
        states.write(s);
        answered = commands.wait([&](const auto& v) { return find_seq(v, seq).has_value(); }, 1s);
      }
      ASSERT_TRUE(answered) << "no command for state " << seq << "; log " << log;
      ASSERT_TRUE(diagnostics.wait([&](const auto& v) { return find_seq(v, seq).has_value(); }, 5s));
      robot.apply(*find_seq(commands.samples(), seq), 0.005);
    }

    const auto cmds = commands.samples();
    const auto diags = diagnostics.samples();
    std::set<std::uint64_t> answered;
    for (const auto& c : cmds) answered.insert(c.state_seq());
    EXPECT_EQ(answered.size(), last + 1) << "a command for every state (0: the warm-up), none for others";
    const auto sequence_commands = std::count_if(cmds.begin(), cmds.end(), [](const auto& c) { return c.state_seq() > 0; });
    EXPECT_LE(sequence_commands, static_cast<long>(last) + 4) << "a state is answered once (resent ones aside)";
    for (std::uint64_t seq = 1; seq <= last; ++seq) {
      const auto c = find_seq(cmds, seq);
      const auto d = find_seq(diags, seq);
      ASSERT_TRUE(c && d) << seq;
      const bool guard_missing = seq >= 18 && seq <= 20;
      const bool nan_state = seq >= 25 && seq <= 27;
      EXPECT_EQ(c->mode(), guard_missing || nan_state ? hqp::msg::kHold : hqp::msg::kTrack)
          << "state " << seq << ": " << d->status_text();
      EXPECT_EQ(c->velocity().size(), robot.names.size());
      if (nan_state) {
        // Answered by a hold, no problem built; the diagnostics name the entry.
        EXPECT_EQ(d->status(), static_cast<int32_t>(hqp::Status::InvalidInput)) << d->status_text();
        EXPECT_EQ(d->status_text(), "state ignored: state joint '" + robot.names[3] + "' position is nan; hold");
        for (uint32_t rows : d->level_rows()) EXPECT_EQ(rows, 0u) << seq;
        continue;
      }
      EXPECT_EQ(d->status(), 0) << d->status_text();
      ASSERT_EQ(d->level_names().size(), 6u);
      EXPECT_EQ(d->level_names()[3], "probe");
      EXPECT_EQ(d->level_rows()[0], static_cast<uint32_t>(n - 6)) << "joint limits unaffected";
      EXPECT_EQ(d->level_rows()[1], 12u) << "feet unaffected";
      EXPECT_EQ(d->level_rows()[2], guard_missing ? 0u : 2u);
      const bool bad = seq >= 5 && seq <= 13;
      EXPECT_EQ(d->level_rows()[3], bad ? 0u : 2u) << "state " << seq;
      EXPECT_EQ(d->level_rows()[4], 3u);
      if (bad) {
        ASSERT_EQ(d->rejected_blocks().size(), 1u) << seq;
        const char* kind = seq <= 7 ? "probe: non-finite J" : seq <= 10 ? "probe: wrong column count" : "probe: lb > ub";
        EXPECT_EQ(d->rejected_blocks()[0].rfind(kind, 0), 0u) << d->rejected_blocks()[0];
      } else {
        EXPECT_TRUE(d->rejected_blocks().empty()) << seq << ": " << d->rejected_blocks()[0];
      }
      if (guard_missing) {
        EXPECT_NE(d->status_text().find("hold: guard"), std::string::npos) << d->status_text();
      }
    }
    // Tracking commands move the robot (the hand target is away); hold commands are zero.
    double moving = 0, held = 0;
    for (const auto& c : cmds)
      for (double v : c.velocity()) (c.mode() == hqp::msg::kTrack ? moving : held) += std::abs(v);
    EXPECT_GT(moving, 1e-3);
    EXPECT_EQ(held, 0.0);
  }
  EXPECT_EQ(hqp::test::count_lines_with(log, "block 'probe' rejected: non-finite J"), 1) << hqp::test::read_text(log);
  EXPECT_EQ(hqp::test::count_lines_with(log, "block 'probe' rejected: wrong column count"), 1);
  EXPECT_EQ(hqp::test::count_lines_with(log, "block 'probe' rejected: lb > ub"), 1);
  EXPECT_EQ(hqp::test::count_lines_with(log, "command: hold") - warmup_holds, 2);
  EXPECT_EQ(hqp::test::count_lines_with(log, "command: hold (state ignored: state joint"), 1);
  EXPECT_EQ(hqp::test::count_lines_with(log, "state ignored: state joint '" + robot.names[3] + "' position is nan"), 2)
      << "once as the reason, once in the hold line";
  EXPECT_EQ(hqp::test::count_lines_with(log, "command: tracking again") - warmup_resumes, 2);
  hqp::test::clean_shm();
}

}  // namespace
