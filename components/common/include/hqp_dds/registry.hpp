// The known message types, type-erased: tools that handle "any topic of the graph" (hqp-topic,
// hqp-test-pub, the round-trip mirror) look a type up by its wire name and work on void*.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace eprosima::fastdds::dds { class TopicDataType; }

namespace hqp::dds {

struct KnownType {
  std::string wire_name;      // DDS type name, e.g. "hqp_msgs::msg::dds_::RobotState_"
  std::string short_name;     // e.g. "RobotState"
  std::string default_topic;  // topic base name, e.g. "robot_state" (see topics.hpp)
  bool latched;               // QoS preset of its topic: latched (true) or stream
  bool keyed;
  std::function<eprosima::fastdds::dds::TopicDataType*()> make_type;  // new generated type
  std::function<std::string(const void*)> to_json;
  std::function<void(void*, uint64_t)> fill_example;  // samples:: message number seq
  std::function<bool(const void*, const void*)> equal;
};

const std::vector<KnownType>& known_types();

// By wire name, short name or default topic name; nullptr if unknown.
const KnownType* find_known_type(std::string_view name);

}  // namespace hqp::dds
