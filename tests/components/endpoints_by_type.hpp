// Type-erased writers/readers of the known types on the round-trip topics
// rt/<ns>/ping/<topic> and rt/<ns>/pong/<topic>, shared by the test and its mirror process.
#pragma once

#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

#include "hqp_dds/participant.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/registry.hpp"

namespace hqp::test {

namespace fdds = eprosima::fastdds::dds;

inline std::string ping_topic(const dds::Participant& p, const dds::KnownType& k) {
  return p.topic_name("ping/" + k.default_topic);
}
inline std::string pong_topic(const dds::Participant& p, const dds::KnownType& k) {
  return p.topic_name("pong/" + k.default_topic);
}

inline fdds::DataWriter* make_writer(dds::Participant& p, const dds::KnownType& k,
                                     const std::string& topic) {
  fdds::Topic* t = p.topic(topic, fdds::TypeSupport(k.make_type()));
  return p.publisher()->create_datawriter(
      t, k.latched ? dds::latched_writer_qos() : dds::stream_writer_qos(dds::kUntimed));
}

inline fdds::DataReader* make_reader(dds::Participant& p, const dds::KnownType& k,
                                     const std::string& topic,
                                     fdds::DataReaderListener* listener = nullptr) {
  fdds::Topic* t = p.topic(topic, fdds::TypeSupport(k.make_type()));
  return p.subscriber()->create_datareader(
      t, k.latched ? dds::latched_reader_qos() : dds::stream_reader_qos(dds::kUntimed), listener,
      listener != nullptr ? fdds::StatusMask::data_available() : fdds::StatusMask::none());
}

}  // namespace hqp::test
