#include "hqp_dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/TCPTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPTransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <fstream>

#include "hqp_dds/log.hpp"
#include "hqp_dds/topics.hpp"

namespace hqp::dds {

using eprosima::fastrtps::types::ReturnCode_t;

fdds::DomainParticipantQos load_participant_qos(const DdsOptions& opts) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (!std::ifstream(opts.profiles_file).good()) {
    throw DdsError("DDS profile file not found: " + opts.profiles_file);
  }
  factory->load_profiles();
  if (factory->load_XML_profiles_file(opts.profiles_file) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot load DDS profile file " + opts.profiles_file);
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(opts.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("no participant profile '" + opts.participant_profile + "' in " +
                   opts.profiles_file);
  }
  check_transports(qos);
  return qos;
}

void check_transports(const fdds::DomainParticipantQos& qos) {
  namespace rtps = eprosima::fastdds::rtps;
  if (qos.transport().use_builtin_transports) {
    throw DdsError("profile enables the builtin transports (multicast on every interface)");
  }
  const auto& transports = qos.transport().user_transports;
  if (transports.empty()) throw DdsError("profile has no user transport");
  for (const auto& t : transports) {
    if (std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(t)) continue;
    if (auto udp = std::dynamic_pointer_cast<rtps::UDPTransportDescriptor>(t)) {
      if (udp->interfaceWhiteList.empty()) {
        throw DdsError("profile has a UDP transport without interfaceWhiteList");
      }
      continue;
    }
    if (auto tcp = std::dynamic_pointer_cast<rtps::TCPTransportDescriptor>(t)) {
      if (tcp->interfaceWhiteList.empty()) {
        throw DdsError("profile has a TCP transport without interfaceWhiteList");
      }
      continue;
    }
    throw DdsError("profile has a transport of unknown kind");
  }
}

Participant::Participant(const DdsOptions& opts, const std::string& name,
                         fdds::DomainParticipantListener* listener, const fdds::StatusMask& mask)
    : opts_(opts) {
  std::string why;
  if (!valid_namespace(opts.ns, &why)) throw DdsError("bad namespace '" + opts.ns + "': " + why);
  fdds::DomainParticipantQos qos = load_participant_qos(opts);
  qos.name(name);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(opts.domain_id, qos, listener, mask);
  if (participant_ == nullptr) throw DdsError("cannot create participant '" + name + "'");
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create publisher/subscriber of '" + name + "'");
  }
  log::info("DDS participant '", name, "' domain ", opts.domain_id, " namespace '", opts.ns,
            "' profile ", opts.participant_profile, " (", opts.profiles_file, ")");
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::string Participant::topic_name(std::string_view base) const {
  return dds::topic_name(opts_.ns, base);
}

fdds::Topic* Participant::topic(const std::string& full_name, fdds::TypeSupport type) {
  auto it = topics_.find(full_name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw DdsError("topic " + full_name + " already has type " + it->second->get_type_name());
    }
    return it->second;
  }
  if (!participant_->find_type(type.get_type_name()).empty()) {
    // Registered before (another topic of the same type): reuse that registration.
  } else if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register type " + type.get_type_name());
  }
  fdds::Topic* t = participant_->create_topic(full_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("cannot create topic " + full_name);
  topics_.emplace(full_name, t);
  return t;
}

}  // namespace hqp::dds
