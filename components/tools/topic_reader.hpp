// A reader on any topic of the graph: waits for a writer's discovery, takes its type from the
// registry (or RawType when unknown) and a QoS compatible with that writer.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "hqp_dds/graph.hpp"
#include "hqp_dds/participant.hpp"
#include "hqp_dds/registry.hpp"

namespace hqp::tools {

class TopicReader {
 public:
  // Throws hqp::dds::DdsError when no writer of `topic` is discovered within `timeout`.
  TopicReader(dds::Participant& p, const dds::GraphMonitor& graph, const std::string& topic,
              std::chrono::milliseconds timeout, int depth);
  ~TopicReader();
  TopicReader(const TopicReader&) = delete;
  TopicReader& operator=(const TopicReader&) = delete;

  const dds::KnownType* known() const { return known_; }  // nullptr: raw bytes
  const dds::EndpointInfo& writer() const { return writer_; }
  eprosima::fastdds::dds::DataReader* get() const { return reader_; }

  // Takes the next valid sample; its JSON text (known type) or {"bytes": N}.
  bool take(std::string* json, eprosima::fastdds::dds::SampleInfo* info);

 private:
  dds::Participant& participant_;
  const dds::KnownType* known_ = nullptr;
  dds::EndpointInfo writer_;
  eprosima::fastdds::dds::TypeSupport type_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  void* data_ = nullptr;
};

// "rt/..." as is; "/a/b" -> "rt/a/b"; "b" -> topic_name(ns, "b").
std::string resolve_topic(const std::string& arg, const std::string& ns);

}  // namespace hqp::tools
