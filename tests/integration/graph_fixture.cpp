#include "graph_fixture.hpp"

#include <unistd.h>

#include <map>

#include "hqp_dds/stamp.hpp"

namespace hqp::itest {

RunFigures analyse(const std::vector<msg::RobotState>& states, const Eigen::Vector3d& target) {
  runcheck::StateChecker checker(kUrdf, kSrdf, kObstacles, true);
  RunFigures f;
  std::vector<Eigen::Isometry3d> feet0;
  Eigen::Vector3d com0;
  const std::vector<std::string> feet = {"left_sole_link", "right_sole_link"};
  std::map<int, double> below;  // pair -> distance at the first state, for pairs < d_s there
  for (const auto& m : states) {
    const Eigen::VectorXd q = checker.configuration(toSample(m));
    const runcheck::StateMetrics s = checker.check(q);
    if (f.states == 0)
      for (const auto& [pair, d] : s.close)
        if (d < kDs) {
          below[pair] = d;
          f.preexisting += (f.preexisting.empty() ? "" : ", ") + checker.pairName(pair);
        }
    for (const auto& [pair, d] : s.close) {
      auto it = below.find(pair);
      if (it != below.end()) {
        f.preexisting_decrease = std::max(f.preexisting_decrease, it->second - d);
        continue;
      }
      if (d < f.min_distance) {
        f.min_distance = d;
        f.closest_pair = checker.pairName(pair);
      }
      if (d < f.min_table_distance) {
        const std::string name = checker.pairName(pair);
        if (name.find("table") != std::string::npos) {
          f.min_table_distance = d;
          f.closest_table_pair = name;
        }
      }
    }
    ++f.states;
    if (s.limit_violation > f.max_limit_violation) {
      f.max_limit_violation = s.limit_violation;
      f.worst_joint = s.worst_joint;
    }
    if (feet0.empty()) {
      for (const auto& n : feet) feet0.push_back(checker.framePose(n));
      com0 = checker.com();
    }
    for (size_t k = 0; k < feet.size(); ++k) {
      const Eigen::Isometry3d X = checker.framePose(feet[k]);
      f.feet_drift = std::max(f.feet_drift, (X.translation() - feet0[k].translation()).norm());
      f.feet_rot_drift = std::max(f.feet_rot_drift, runcheck::rotationAngle(feet0[k].linear(), X.linear()));
    }
    f.com_drift = std::max(f.com_drift, (checker.com() - com0).norm());
    f.hand_error.push_back((checker.framePose(kHandFrame).translation() - target).norm());
    f.stamp.push_back(toSample(m).stamp);
  }
  return f;
}

Graph::Graph(int domain, const std::string& name) {
  opts = dds::options_from_env();
  opts.domain_id = domain;
  opts.ns = test::unique_namespace(name);
  dir = test::make_temp_dir("hqp_it_" + name);
  participant = std::make_unique<dds::Participant>(opts, "integration_test");
  auto& p = *participant;
  state_reader = std::make_unique<dds::Reader<msg::RobotState>>(
      p, p.topic_name(dds::topics::robot_state), dds::stream_reader_qos(dds::kUntimed), &states);
  command_reader = std::make_unique<dds::Reader<msg::JointVelocityCommand>>(
      p, p.topic_name(dds::topics::joint_velocity_command), dds::stream_reader_qos(dds::kUntimed), &commands);
  diag_reader = std::make_unique<dds::Reader<msg::SolverDiagnostics>>(
      p, p.topic_name(dds::topics::solver_diagnostics), dds::stream_reader_qos(dds::kUntimed), &diagnostics);
  target_writer = std::make_unique<dds::Writer<msg::TaskTarget>>(p, p.topic_name(dds::topics::task_targets),
                                                                 dds::latched_writer_qos());
  block_writer = std::make_unique<dds::Writer<msg::ConstraintBlock>>(p, p.topic_name(dds::topics::constraint_blocks),
                                                                     dds::stream_writer_qos());
}

Graph::~Graph() {
  // Children first (their participants leave), then ours.
  robot_state.reset();
  collision.reset();
  solver.reset();
  block_writer.reset();
  target_writer.reset();
  diag_reader.reset();
  command_reader.reset();
  state_reader.reset();
  participant.reset();
  test::clean_shm();
}

std::vector<std::string> Graph::dds_args() const {
  return {"--domain", std::to_string(opts.domain_id), "--namespace", opts.ns};
}

void Graph::startSolver(const std::string& stack, std::vector<std::string> extra) {
  std::vector<std::string> argv = {HQP_SOLVER_EXE, "--stack", stack};
  for (auto& a : dds_args()) argv.push_back(a);
  for (auto& a : extra) argv.push_back(a);
  solver = std::make_unique<test::ChildProcess>(test::with_log(argv, log("hqp_solver")));
}

void Graph::startCollision(std::vector<std::string> extra) {
  std::vector<std::string> argv = {HQP_COLLISION_EXE, "--config", kConfig + "/collision_talos.json"};
  for (auto& a : dds_args()) argv.push_back(a);
  for (auto& a : extra) argv.push_back(a);
  collision = std::make_unique<test::ChildProcess>(test::with_log(argv, log("collision")));
}

void Graph::startRobotState(std::vector<std::string> extra) {
  std::vector<std::string> argv = {HQP_ROBOT_STATE_EXE, "--config", kConfig + "/robot_state_talos.json"};
  for (auto& a : dds_args()) argv.push_back(a);
  for (auto& a : extra) argv.push_back(a);
  robot_state = std::make_unique<test::ChildProcess>(test::with_log(argv, log("robot_state")));
}

void Graph::startAll(const std::string& stack, std::vector<std::string> solver_args) {
  startSolver(stack, std::move(solver_args));
  startCollision();
  // robot_state last, once the solver's and collision's readers exist: the first states are
  // answered (not required, but it keeps the start short).
  EXPECT_TRUE(block_writer->wait_for_matched(1, 20s)) << "hqp_solver did not subscribe; " << logs();
  startRobotState();
}

::testing::AssertionResult Graph::waitRunning(std::chrono::milliseconds timeout) {
  const size_t c0 = commands.size(), d0 = diagnostics.size();
  // Tracking commands: the solver holds until every required block (the collision block, whose
  // first computation takes a while) has arrived, and the tests assume a running graph.
  if (!commands.wait([&](const auto& v) { return v.size() > c0 + 10 && v.back().mode() == msg::kTrack; }, timeout))
    return ::testing::AssertionFailure() << "no tracking commands from hqp_solver; " << logs();
  if (!diagnostics.wait([&](const auto& v) { return v.size() > d0; }, 5s))
    return ::testing::AssertionFailure() << "no diagnostics from hqp_solver; " << logs();
  return ::testing::AssertionSuccess();
}

void Graph::setHandTarget(const Eigen::Vector3d& p) {
  msg::TaskTarget t;
  t.task("right_hand");
  t.kind(msg::kPosition);
  t.header().stamp(dds::now_stamp());
  t.pose().position().x(p.x());
  t.pose().position().y(p.y());
  t.pose().position().z(p.z());
  ASSERT_TRUE(target_writer->wait_for_matched(1, 10s)) << "solver's target reader; " << logs();
  ASSERT_TRUE(target_writer->write(t));
  // Reliable + transient local: wait until the solver acknowledged it.
  ASSERT_EQ(target_writer->get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
}

bool Graph::waitHandNear(const Eigen::Vector3d& p, double tol, std::chrono::milliseconds timeout) {
  return states.wait(
      [&](const auto& v) { return !v.empty() && (probe.hand(v.back()) - p).norm() < tol; }, timeout);
}

bool Graph::waitStates(size_t n, std::chrono::milliseconds timeout) {
  const size_t n0 = states.size();
  return states.wait([&](const auto& v) { return v.size() >= n0 + n; }, timeout);
}

}  // namespace hqp::itest
