// The hqp_solver process: one thread that waits on a DDS WaitSet (state, blocks, targets),
// and on each new RobotState runs one control cycle of the core (hqp_controller) and
// publishes the JointVelocityCommand and the SolverDiagnostics that answer it.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <fastdds/dds/core/condition/WaitSet.hpp>

#include "hqp_controller/block_tracker.hpp"
#include "hqp_controller/controller.hpp"
#include "hqp_dds/endpoints.hpp"
#include "hqp_dds/log_once.hpp"
#include "hqp_dds/qos.hpp"
#include "cycle_timing.hpp"

namespace hqp::solver_node {

struct NodeOptions {
  dds::DdsOptions dds;
  dds::StreamTiming timing;  // QoS of the stream endpoints (deadline, liveliness lease)
};

class SolverNode {
 public:
  SolverNode(controller::StackConfig stack, const NodeOptions& options);
  ~SolverNode();
  // Runs until shutdown_requested(); returns the exit code.
  int run();

 private:
  using Clock = std::chrono::steady_clock;
  double now() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

  void drainBlocks();
  void checkLiveliness();
  void drainTargets();
  void cycle(const msg::RobotState& state, double received, double state_age_us);
  void waitForBlocks(std::uint64_t state_seq);
  // Answers a state the controller refused with a hold command and diagnostics naming why.
  void answerWithHold(const msg::RobotState& state, const std::string& why, double received);
  void publishDiagnostics(const msg::RobotState& state, const controller::BlockTracker::Cycle& blocks,
                          const Result* result, const std::string& status_text, double received);
  void logOnce(const std::string& key, const std::string& line);

  controller::Controller controller_;
  controller::BlockTracker tracker_;
  NodeOptions options_;
  Clock::time_point t0_ = Clock::now();

  dds::Participant participant_;
  dds::Reader<msg::RobotState> state_reader_;
  dds::Reader<msg::ConstraintBlock> block_reader_;
  dds::Reader<msg::TaskTarget> target_reader_;
  dds::Writer<msg::JointVelocityCommand> command_writer_;
  dds::Writer<msg::SolverDiagnostics> diagnostics_writer_;
  eprosima::fastdds::dds::WaitSet waitset_;        // every reader
  eprosima::fastdds::dds::WaitSet block_waitset_;  // blocks only (synchronous wait)

  // Reused messages and buffers: the cycle does not allocate once they are sized.
  msg::RobotState state_;
  msg::ConstraintBlock block_msg_;
  msg::TaskTarget target_msg_;
  msg::JointVelocityCommand command_;
  msg::SolverDiagnostics diagnostics_;
  controller::ExternalBlock scratch_;
  controller::BlockTracker::Cycle blocks_;
  Eigen::VectorXd q_;
  std::uint64_t command_seq_ = 0;
  std::uint64_t cycle_seq_ = 0;
  CycleTiming timing_;  // per-phase histograms, logged once at exit

  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, std::set<std::string>> ids_of_writer_;
  log::LogOnce logged_{"ignored states and targets"};
  bool state_ok_logged_ = false;
  bool holding_ = false;
};

}  // namespace hqp::solver_node
