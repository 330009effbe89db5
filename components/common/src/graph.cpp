#include "hqp_dds/graph.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/participant/RTPSParticipantListener.h>

#include <sstream>

namespace hqp::dds {
namespace rtps = eprosima::fastrtps::rtps;
namespace fdds = eprosima::fastdds::dds;

namespace {

template <class T>
std::string str(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

template <class ProxyData>
EndpointInfo make_info(const ProxyData& d, bool writer) {
  EndpointInfo e;
  e.topic = d.topicName().to_string();
  e.type = d.typeName().to_string();
  e.writer = writer;
  e.reliable = d.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = d.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  e.keyed = d.topicKind() == rtps::WITH_KEY;
  e.participant = str(d.guid().guidPrefix);
  return e;
}

}  // namespace

void GraphMonitor::on_publisher_discovery(fdds::DomainParticipant* self, rtps::WriterDiscoveryInfo&& info) {
  if (self != nullptr && info.info.guid().guidPrefix == self->guid().guidPrefix) return;  // ours
  const std::string guid = str(info.info.guid());
  std::lock_guard<std::mutex> lock(mutex_);
  if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
    endpoints_.erase(guid);
  } else {
    endpoints_[guid] = make_info(info.info, true);
  }
  changed_.notify_all();
}

void GraphMonitor::on_subscriber_discovery(fdds::DomainParticipant* self, rtps::ReaderDiscoveryInfo&& info) {
  if (self != nullptr && info.info.guid().guidPrefix == self->guid().guidPrefix) return;  // ours
  const std::string guid = str(info.info.guid());
  std::lock_guard<std::mutex> lock(mutex_);
  if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
    endpoints_.erase(guid);
  } else {
    endpoints_[guid] = make_info(info.info, false);
  }
  changed_.notify_all();
}

std::vector<EndpointInfo> GraphMonitor::endpoints() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<EndpointInfo> v;
  for (const auto& [guid, e] : endpoints_) v.push_back(e);
  return v;
}

std::vector<TopicInfo> GraphMonitor::topics() const {
  std::map<std::string, TopicInfo> by_name;
  for (const EndpointInfo& e : endpoints()) {
    TopicInfo& t = by_name[e.topic];
    t.topic = e.topic;
    if (e.writer || t.type.empty()) t.type = e.type;
    (e.writer ? t.writers : t.readers) += 1;
  }
  std::vector<TopicInfo> v;
  for (auto& [name, t] : by_name) v.push_back(t);
  return v;
}

std::optional<EndpointInfo> GraphMonitor::wait_for_writer(const std::string& topic,
                                                          std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  std::optional<EndpointInfo> found;
  changed_.wait_for(lock, timeout, [&] {
    for (const auto& [guid, e] : endpoints_) {
      if (e.writer && e.topic == topic) {
        found = e;
        return true;
      }
    }
    return false;
  });
  return found;
}

bool GraphMonitor::wait_for_topic(const std::string& topic, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] {
    for (const auto& [guid, e] : endpoints_) {
      if (e.topic == topic) return true;
    }
    return false;
  });
}

}  // namespace hqp::dds
