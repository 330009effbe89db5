#include "collision_node.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <string>
#include <utility>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "hqp_dds/log.hpp"
#include "hqp_dds/log_once.hpp"

namespace hqp::components {

namespace fdds = eprosima::fastdds::dds;

CollisionNode::CollisionNode(DamperBlockBuilder& builder, dds::Writer<msg::ConstraintBlock>& writer)
    : builder_(builder), writer_(writer) {}

CollisionNode::~CollisionNode() { stop(); }

void CollisionNode::start() { worker_ = std::thread([this] { work(); }); }

void CollisionNode::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

CollisionStats CollisionNode::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void CollisionNode::on_data_available(fdds::DataReader* reader) {
  fdds::SampleInfo info;
  while (reader->take_next_sample(&incoming_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (stalled_.exchange(false)) log::info("state stream resumed (seq ", incoming_.seq(), ")");
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.received;
      if (has_pending_) ++stats_.superseded;
      std::swap(incoming_, pending_);  // moves, no copy of the vectors
      has_pending_ = true;
    }
    wake_.notify_one();
  }
}

void CollisionNode::on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus&) {
  // Fires every deadline period while the state is missing: log the stall once.
  if (!stalled_.exchange(true)) log::warn("no robot state within the deadline: no block published until it resumes");
}

void CollisionNode::work() {
  msg::RobotState state;
  msg::ConstraintBlock block;
  log::LogOnce logged_reasons{"ignored states"};
  bool first = true;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return has_pending_ || stop_; });
      if (stop_) return;
      std::swap(state, pending_);
      has_pending_ = false;
    }
    const auto t0 = std::chrono::steady_clock::now();
    std::string why;
    bool ok = false;
    try {
      ok = builder_.build(state, block, &why);
    } catch (const std::exception& e) {
      // A failure inside the distance computation must not end the process (an exception
      // leaving this thread would terminate it): the state is refused, the next one is tried.
      why = std::string("block computation failed: ") + e.what();
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!ok) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.refused;
      if (logged_reasons.first(why)) log::warn("state seq ", state.seq(), " ignored: ", why);
      continue;
    }
    writer_.write(block);
    if (first) {
      log::info("first block published: state seq ", state.seq(), ", ", block.rows(), " row(s) of ",
                builder_.included_pairs(), " pair(s) within d_inc (", builder_.active_pairs(), " within d_i), ",
                builder_.narrow_phase_pairs(), " pair(s) past the broad phase, ", ms, " ms");
      first = false;
    }
    if (builder_.uncertified_distances() > 0 && !uncertified_logged_) {
      // A distance the narrow phase could not certify: a conservative bound was used.
      uncertified_logged_ = true;
      log::warn("state seq ", state.seq(), ": a pair's distance could not be certified by GJK/EPA; a "
                "conservative bound is used (geometry/README.md, Narrow phase check)");
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.published;
    stats_.recomputed_distances = builder_.recomputed_distances();
    stats_.uncertified_distances = builder_.uncertified_distances();
    if (ms > stats_.max_compute_ms) stats_.max_compute_ms = ms;
    stats_.max_rows = std::max(stats_.max_rows, block.rows());
    stats_.max_included_pairs = std::max(stats_.max_included_pairs, builder_.included_pairs());
    stats_.max_active_pairs = std::max(stats_.max_active_pairs, builder_.active_pairs());
  }
}

}  // namespace hqp::components
