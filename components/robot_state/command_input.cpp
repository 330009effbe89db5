#include "command_input.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "command_check.hpp"
#include "hqp_dds/log.hpp"
#include "timed_loop.hpp"

namespace hqp::components {

namespace fdds = eprosima::fastdds::dds;

CommandInput::CommandInput(const StateLayout& layout) : layout_(layout) {
  latest_.v = Eigen::VectorXd::Zero(layout.nv());
  v_ = Eigen::VectorXd::Zero(layout.nv());
}

void CommandInput::on_data_available(fdds::DataReader* reader) {
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const int64_t now = monotonic_ns();
    std::string reason;
    if (!command_to_velocity(sample_, layout_, v_, &reason)) {
      ++rejected_;
      // Once per distinct reason: a misconfigured solver at 1 kHz must not flood the log.
      if (logged_reasons_.first(reason)) {
        log::warn("command seq ", sample_.seq(), " ignored: ", reason,
                  " (further commands refused for this reason are not logged)");
      }
      continue;
    }
    ++accepted_;
    std::lock_guard<std::mutex> lock(mutex_);
    latest_.v = v_;
    latest_.received_ns = now;
    latest_.seq = sample_.seq();
    latest_.state_seq = sample_.state_seq();
    latest_.hold = sample_.mode() == msg::kHold;
    has_latest_ = true;
  }
}

bool CommandInput::latest(AcceptedCommand& out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!has_latest_) return false;
  out.v = latest_.v;
  out.received_ns = latest_.received_ns;
  out.seq = latest_.seq;
  out.state_seq = latest_.state_seq;
  out.hold = latest_.hold;
  return true;
}

}  // namespace hqp::components
