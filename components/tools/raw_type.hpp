// A TopicDataType for a type hqp-topic does not know: keeps the serialized bytes, so that
// `hz` and `echo` (sizes only) work on any topic. Data is a std::vector<unsigned char>.
#pragma once

#include <string>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace hqp::tools {

class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  using Data = std::vector<unsigned char>;
  RawType(const std::string& type_name, bool keyed);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* ihandle,
              bool force_md5 = false) override;
};

}  // namespace hqp::tools
