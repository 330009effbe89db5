#include "raw_type.hpp"

#include <cstring>

namespace hqp::tools {

namespace rtps = eprosima::fastrtps::rtps;

RawType::RawType(const std::string& type_name, bool keyed) {
  setName(type_name.c_str());
  m_typeSize = 64 * 1024;  // initial payload size; the pools grow for larger samples
  m_isGetKeyDefined = keyed;
}

bool RawType::serialize(void* data, rtps::SerializedPayload_t* payload) {
  const Data& d = *static_cast<Data*>(data);
  if (d.size() > payload->max_size) return false;
  std::memcpy(payload->data, d.data(), d.size());
  payload->length = static_cast<uint32_t>(d.size());
  return true;
}

bool RawType::deserialize(rtps::SerializedPayload_t* payload, void* data) {
  Data& d = *static_cast<Data*>(data);
  d.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawType::getSerializedSizeProvider(void* data) {
  return [data] { return static_cast<uint32_t>(static_cast<Data*>(data)->size()); };
}

void* RawType::createData() { return new Data(); }
void RawType::deleteData(void* data) { delete static_cast<Data*>(data); }

// The key is opaque to us; remote writers send the key hash with every keyed sample.
bool RawType::getKey(void*, rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace hqp::tools
