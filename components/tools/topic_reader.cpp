#include "topic_reader.hpp"

#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "hqp_dds/topics.hpp"
#include "raw_type.hpp"

namespace hqp::tools {

namespace fdds = eprosima::fastdds::dds;

std::string resolve_topic(const std::string& arg, const std::string& ns) {
  if (arg.rfind("rt/", 0) == 0) return arg;
  if (!arg.empty() && arg[0] == '/') return "rt" + arg;
  return dds::topic_name(ns, arg);
}

TopicReader::TopicReader(dds::Participant& p, const dds::GraphMonitor& graph,
                         const std::string& topic, std::chrono::milliseconds timeout, int depth)
    : participant_(p) {
  auto w = graph.wait_for_writer(topic, timeout);
  if (!w) {
    throw dds::DdsError("no writer of " + topic + " discovered within " +
                        std::to_string(timeout.count()) + " ms");
  }
  writer_ = *w;
  known_ = dds::find_known_type(writer_.type);
  if (known_ != nullptr && known_->wire_name != writer_.type) known_ = nullptr;
  type_ = fdds::TypeSupport(known_ != nullptr ? known_->make_type()
                                              : new RawType(writer_.type, writer_.keyed));
  fdds::Topic* t = p.topic(topic, type_);

  // Request no more than the writer offers: reliable/transient-local only if it is.
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind =
      writer_.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      writer_.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  reader_ = p.subscriber()->create_datareader(t, qos);
  if (reader_ == nullptr) throw dds::DdsError("cannot create a reader on " + topic);
  data_ = type_->createData();
}

TopicReader::~TopicReader() {
  if (reader_ != nullptr) participant_.subscriber()->delete_datareader(reader_);
  if (data_ != nullptr) type_->deleteData(data_);
}

bool TopicReader::take(std::string* json, fdds::SampleInfo* info) {
  while (reader_->take_next_sample(data_, info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info->valid_data) continue;
    if (json != nullptr) {
      *json = known_ != nullptr
                  ? known_->to_json(data_)
                  : "{\"bytes\": " + std::to_string(static_cast<RawType::Data*>(data_)->size()) + "}";
    }
    return true;
  }
  return false;
}

}  // namespace hqp::tools
