// Discovery of the graph: a DomainParticipantListener that records every remote writer and
// reader (topic, type, QoS) from on_publisher_discovery / on_subscriber_discovery, except those
// of the participant it listens to. Pass it to a
// Participant (the mask does not gate discovery callbacks, so StatusMask::none() is fine).
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

namespace hqp::dds {

struct EndpointInfo {
  std::string topic;
  std::string type;
  bool writer = false;           // false: reader
  bool reliable = false;
  bool transient_local = false;  // durability >= TRANSIENT_LOCAL
  bool keyed = false;
  std::string participant;       // GUID prefix of its participant
};

struct TopicInfo {
  std::string topic;
  std::string type;  // the writers' type (else the readers')
  int writers = 0;
  int readers = 0;
};

class GraphMonitor : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

  std::vector<EndpointInfo> endpoints() const;
  std::vector<TopicInfo> topics() const;  // sorted by topic name

  // The first remote writer of `topic` (waits for its discovery); nullopt on timeout.
  std::optional<EndpointInfo> wait_for_writer(const std::string& topic,
                                              std::chrono::milliseconds timeout) const;
  // Until some remote endpoint (writer or reader) of `topic` is known; false on timeout.
  bool wait_for_topic(const std::string& topic, std::chrono::milliseconds timeout) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, EndpointInfo> endpoints_;  // by endpoint GUID
};

}  // namespace hqp::dds
