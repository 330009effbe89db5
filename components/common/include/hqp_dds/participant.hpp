// A DomainParticipant created from the project's XML profile file, with one Publisher and one
// Subscriber, deleted with everything it contains when the object goes away.
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "hqp_dds/error.hpp"
#include "hqp_dds/options.hpp"

namespace hqp::dds {

namespace fdds = eprosima::fastdds::dds;

// Loads opts.profiles_file and returns the participant QoS of opts.participant_profile
// (factory load_profiles() + load_XML_profiles_file(); never a copy of PARTICIPANT_QOS_DEFAULT,
// which ignores the XML). Throws DdsError when the file or the profile cannot be loaded, or
// when check_transports() rejects it.
fdds::DomainParticipantQos load_participant_qos(const DdsOptions& opts);

// The network rule: builtin transports off, at least one user transport, and every UDP/TCP
// transport restricted by an interface whitelist. Throws DdsError naming the violation.
void check_transports(const fdds::DomainParticipantQos& qos);

class Participant {
 public:
  // Creates the participant on opts.domain_id, named `name`. Pass the listener's mask: keep
  // StatusMask::none() when readers/writers have their own listeners (a participant listener
  // with StatusMask::all() swallows their on_data_available). Discovery callbacks
  // (on_publisher_discovery, ...) are delivered whatever the mask.
  Participant(const DdsOptions& opts, const std::string& name,
              fdds::DomainParticipantListener* listener = nullptr,
              const fdds::StatusMask& mask = fdds::StatusMask::none());
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DomainParticipant* get() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  const DdsOptions& options() const { return opts_; }

  // "rt/<ns>/<base>" in this participant's namespace.
  std::string topic_name(std::string_view base) const;

  // Registers `type` (once per type name) and returns the topic `full_name`, created on first
  // use. Throws DdsError if the topic exists with another type or cannot be created.
  fdds::Topic* topic(const std::string& full_name, fdds::TypeSupport type);

 private:
  DdsOptions opts_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
};

}  // namespace hqp::dds
