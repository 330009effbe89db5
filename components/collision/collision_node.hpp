// The DDS side of collision: the state reader's listener only moves the newest sample into a
// slot and wakes a worker thread (the DDS thread never runs FCL); the worker builds the block
// from the newest state and publishes it. States that arrive while the worker is busy replace
// the waiting one (the solver wants the block of the latest state, not a backlog).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "damper_block.hpp"
#include "hqp_dds/endpoints.hpp"

namespace hqp::components {

struct CollisionStats {
  uint64_t received = 0, published = 0, superseded = 0, refused = 0;
  double max_compute_ms = 0.0;
  // Largest block (rows) and most pairs within d_inc and d_i in one block: the cost of d_inc.
  uint32_t max_rows = 0;
  int max_included_pairs = 0, max_active_pairs = 0;
  int recomputed_distances = 0, uncertified_distances = 0;  // geometry::CollisionData's counts
};

class CollisionNode : public eprosima::fastdds::dds::DataReaderListener {
 public:
  CollisionNode(DamperBlockBuilder& builder, dds::Writer<msg::ConstraintBlock>& writer);
  ~CollisionNode() override;

  void start();
  void stop();  // joins the worker
  CollisionStats stats() const;

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override;

 private:
  void work();

  DamperBlockBuilder& builder_;
  dds::Writer<msg::ConstraintBlock>& writer_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool has_pending_ = false, stop_ = false;
  msg::RobotState incoming_, pending_;  // incoming_: DDS thread only
  std::atomic<bool> stalled_{false};
  std::thread worker_;
  CollisionStats stats_;  // under mutex_
  bool uncertified_logged_ = false;  // worker thread only
};

}  // namespace hqp::components
