#include "hqp_dds/qos.hpp"

namespace hqp::dds {

eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds d) {
  if (d.count() <= 0) return eprosima::fastrtps::c_TimeInfinite;
  const auto ns = d.count();
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1000000000LL),
                                        static_cast<uint32_t>(ns % 1000000000LL));
}

namespace {

template <class Qos>
void apply_stream(Qos& q, const StreamTiming& t) {
  q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.deadline().period = to_duration(t.deadline);
  q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = to_duration(t.liveliness_lease);
}

template <class Qos>
void apply_latched(Qos& q, int depth) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth < 1 ? 1 : depth;
}

}  // namespace

fdds::DataWriterQos stream_writer_qos(const StreamTiming& timing) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  apply_stream(q, timing);
  // The writer asserts its liveliness this often (Fast DDS: must be < 0.7 lease).
  if (timing.liveliness_lease.count() > 0) {
    q.liveliness().announcement_period = to_duration(timing.liveliness_lease * 2 / 5);
  }
  return q;
}

fdds::DataReaderQos stream_reader_qos(const StreamTiming& timing) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply_stream(q, timing);
  return q;
}

fdds::DataWriterQos latched_writer_qos(int depth) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  apply_latched(q, depth);
  // A reader that matches after the write (a late joiner, or one whose discovery finishes after
  // it) gets the sample at the writer's next heartbeat. Fast DDS's default period, 3 s, was how
  // long a target took to reach an hqp-record started before hqp-target (3.14 s in three runs).
  q.reliable_writer_qos().times.heartbeatPeriod = to_duration(kLatchedHeartbeat);
  return q;
}

fdds::DataReaderQos latched_reader_qos(int depth) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply_latched(q, depth);
  return q;
}

}  // namespace hqp::dds
