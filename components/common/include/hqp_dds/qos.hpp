// The project's QoS presets (docs/dds.md, "QoS").
//
//  stream  - robot_state, joint_states, joint_velocity_command, constraint_blocks,
//            solver_diagnostics: BEST_EFFORT, VOLATILE, KEEP_LAST 1 (per instance), a deadline
//            and an AUTOMATIC liveliness lease, so that a reader learns within
//            milliseconds that its peer is dead or stalled (the matched count only drops when
//            the participant lease expires).
//  latched - task_targets and configuration: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST depth per
//            instance: a late joiner gets the latest sample of every instance, within the
//            writer's heartbeat period (kLatchedHeartbeat; Fast DDS's default is 3 s).
//
// Compatibility (DDS request/offer): a writer's deadline and lease must be <= the reader's.
#pragma once

#include <chrono>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace hqp::dds {

namespace fdds = eprosima::fastdds::dds;

struct StreamTiming {
  std::chrono::nanoseconds deadline{std::chrono::milliseconds(20)};          // 0 = none
  std::chrono::nanoseconds liveliness_lease{std::chrono::milliseconds(50)};  // 0 = infinite
};

// A deadline and a liveliness lease given in milliseconds (0: none / infinite), as the processes'
// flags and configuration files hold them (checked finite and in range there).
inline StreamTiming stream_timing_ms(double deadline_ms, double lease_ms) {
  auto ns = [](double ms) { return std::chrono::nanoseconds(static_cast<long long>(ms * 1e6)); };
  return StreamTiming{ns(deadline_ms), ns(lease_ms)};
}

// No deadline, infinite lease: for tools and loggers, compatible with every stream writer.
inline constexpr StreamTiming kUntimed{std::chrono::nanoseconds(0), std::chrono::nanoseconds(0)};

// 0 -> infinite.
eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds d);

fdds::DataWriterQos stream_writer_qos(const StreamTiming& timing = {});
fdds::DataReaderQos stream_reader_qos(const StreamTiming& timing = {});

inline constexpr std::chrono::milliseconds kLatchedHeartbeat{100};
fdds::DataWriterQos latched_writer_qos(int depth = 1);
fdds::DataReaderQos latched_reader_qos(int depth = 1);

}  // namespace hqp::dds
