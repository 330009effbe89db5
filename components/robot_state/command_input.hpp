// The command side of robot_state: a DataReaderListener that validates each
// JointVelocityCommand in the DDS thread (command_check.hpp) and keeps the latest accepted one
// for the control loop. A refused command is logged once per distinct reason and otherwise
// ignored: it neither moves the robot nor counts as a sign of life of the commander.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "hqp_dds/log_once.hpp"
#include "hqp_dds/types.hpp"
#include "state_layout.hpp"

namespace hqp::components {

struct AcceptedCommand {
  Eigen::VectorXd v;        // size nv; zero for hold
  int64_t received_ns = 0;  // monotonic_ns() at reception
  uint64_t seq = 0;
  uint64_t state_seq = 0;   // the state the command answers
  bool hold = false;
};

class CommandInput : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit CommandInput(const StateLayout& layout);

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

  // Copies the latest accepted command into out (no allocation once out.v has size nv);
  // false while none was accepted.
  bool latest(AcceptedCommand& out) const;

  uint64_t accepted() const { return accepted_.load(); }
  uint64_t rejected() const { return rejected_.load(); }

 private:
  const StateLayout& layout_;
  mutable std::mutex mutex_;
  AcceptedCommand latest_;
  bool has_latest_ = false;
  // DDS thread only:
  hqp::msg::JointVelocityCommand sample_;
  Eigen::VectorXd v_;
  log::LogOnce logged_reasons_{"ignored commands"};
  std::atomic<uint64_t> accepted_{0}, rejected_{0};
};

}  // namespace hqp::components
