// The TALOS control graph as real processes (robot_state, collision, hqp_solver) for the
// integration tests, with the test as an extra participant: it records robot_state, the
// commands and the diagnostics, and publishes task targets and constraint blocks. Each test
// has its own domain id and a namespace with the test's pid; process logs go to a directory
// under $TMPDIR that the failure messages name. Teardown: SIGTERM (then SIGKILL) every child,
// `fastdds shm clean`.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "component_support.hpp"
#include "hqp_dds/endpoints.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/topics.hpp"
#include "run_check.hpp"

namespace hqp::itest {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

inline const std::string kConfig = HQP_COMPONENTS_CONFIG_DIR;
inline const std::string kRobots = HQP_TALOS_DIR;
inline const std::string kUrdf = kRobots + "/talos_reduced.urdf";
inline const std::string kSrdf = kRobots + "/talos.srdf";
inline const std::string kObstacles = kConfig + "/obstacles_talos.json";
inline const std::string kHandFrame = "gripper_right_base_link";
inline constexpr double kDs = 0.005;  // collision_talos.json d_s

inline runcheck::StateSample toSample(const msg::RobotState& m) {
  runcheck::StateSample s;
  s.seq = m.seq();
  s.stamp = m.header().stamp().sec() + 1e-9 * m.header().stamp().nanosec();
  s.names = m.name();
  s.position = m.position();
  s.has_free_flyer = m.has_free_flyer();
  const auto& p = m.base_pose();
  s.base = {p.position().x(),    p.position().y(),    p.position().z(), p.orientation().x(),
            p.orientation().y(), p.orientation().z(), p.orientation().w()};
  return s;
}

// Hand position of a state (own kinematics instance: safe inside a Collector predicate).
class HandProbe {
 public:
  HandProbe() : checker_(kUrdf, "", "", true) {}
  Eigen::Vector3d hand(const msg::RobotState& m) {
    checker_.kinematics(checker_.configuration(toSample(m)));
    return checker_.framePose(kHandFrame).translation();
  }

 private:
  runcheck::StateChecker checker_;
};

// Whole-run figures over recorded states (the metrics of run_check at every sample).
struct RunFigures {
  size_t states = 0;
  double max_limit_violation = 0;
  std::string worst_joint;
  // Smallest distance of the pairs that were at or above d_s at the first state.
  double min_distance = 1e300;
  std::string closest_pair;
  // The same, of the pairs with the table (obstacles_talos.json): the fingertips against it are
  // the case of the block-lag limitation (docs/deployment.md), apart from the legs' own pairs.
  double min_table_distance = 1e300;
  std::string closest_table_pair;
  // Pairs already closer than d_s at the first state (talos.srdf leaves a few gripper-internal
  // pairs of one rigid body enabled: their distance cannot change): names, and by how much
  // their distance decreased at most (must stay ~0).
  std::string preexisting;
  double preexisting_decrease = 0;
  double feet_drift = 0, feet_rot_drift = 0, com_drift = 0;
  std::vector<double> hand_error;  // per state, to `target`
  std::vector<double> stamp;       // per state
};
RunFigures analyse(const std::vector<msg::RobotState>& states, const Eigen::Vector3d& target);

class Graph {
 public:
  Graph(int domain, const std::string& name);
  ~Graph();

  void startSolver(const std::string& stack = kConfig + "/talos_stack.json", std::vector<std::string> extra = {});
  void startCollision(std::vector<std::string> extra = {});
  void startRobotState(std::vector<std::string> extra = {});
  // The three in order, then waits until the solver answers states.
  void startAll(const std::string& stack = kConfig + "/talos_stack.json", std::vector<std::string> solver_args = {});
  // Until tracking commands (not holds) and a diagnostics sample arrived after this call.
  ::testing::AssertionResult waitRunning(std::chrono::milliseconds timeout = 30s);

  void setHandTarget(const Eigen::Vector3d& p);
  // Waits until the hand is within tol of p (on the newest state).
  bool waitHandNear(const Eigen::Vector3d& p, double tol, std::chrono::milliseconds timeout);
  // Sleep-free pause: waits for `n` more robot states (the robot's own clock).
  bool waitStates(size_t n, std::chrono::milliseconds timeout);

  std::string log(const std::string& process) const { return dir + "/" + process + ".log"; }
  std::string logs() const { return "logs in " + dir; }
  dds::DdsOptions opts;
  std::string dir;

  std::unique_ptr<test::ChildProcess> solver, collision, robot_state;
  test::Collector<msg::RobotState> states;
  test::Collector<msg::JointVelocityCommand> commands;
  test::Collector<msg::SolverDiagnostics> diagnostics;
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::Reader<msg::RobotState>> state_reader;
  std::unique_ptr<dds::Reader<msg::JointVelocityCommand>> command_reader;
  std::unique_ptr<dds::Reader<msg::SolverDiagnostics>> diag_reader;
  std::unique_ptr<dds::Writer<msg::TaskTarget>> target_writer;
  std::unique_ptr<dds::Writer<msg::ConstraintBlock>> block_writer;

  HandProbe probe;

 private:
  std::vector<std::string> dds_args() const;
};

}  // namespace hqp::itest
