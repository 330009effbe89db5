// hqp_dds_common without any process: options, topic names, the profile file and its
// network rule, QoS presets, the registry.
#include <gtest/gtest.h>

#include <cstdlib>

#include <fastdds/rtps/transport/UDPTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "hqp_cli/parse.hpp"
#include "hqp_dds/json.hpp"
#include "hqp_dds/log_once.hpp"
#include "hqp_dds/participant.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/realtime.hpp"
#include "hqp_dds/registry.hpp"
#include "hqp_dds/samples.hpp"
#include "hqp_dds/topics.hpp"

namespace {

using namespace hqp::dds;
namespace rtps = eprosima::fastdds::rtps;

TEST(Topics, NamesFollowTheRos2Convention) {
  EXPECT_EQ(topic_name("", "robot_state"), "rt/robot_state");
  EXPECT_EQ(topic_name("talos/left", "robot_state"), "rt/talos/left/robot_state");
  EXPECT_TRUE(valid_namespace(""));
  EXPECT_TRUE(valid_namespace("robot_2/arm"));
  EXPECT_FALSE(valid_namespace("/robot"));
  EXPECT_FALSE(valid_namespace("robot/"));
  EXPECT_FALSE(valid_namespace("a//b"));
  EXPECT_FALSE(valid_namespace("a-b"));
}

TEST(Options, FlagsOverrideEnvironment) {
  ::setenv("HQP_DOMAIN_ID", "7", 1);
  ::setenv("HQP_NAMESPACE", "env_ns", 1);
  const char* argv[] = {"prog", "--domain=9", "x", "--ns", "flag_ns", "--dds-profile", "p", "y"};
  DdsOptions o;
  auto rest = parse_dds_flags(8, const_cast<char**>(argv), o);
  EXPECT_EQ(o.domain_id, 9);
  EXPECT_EQ(o.ns, "flag_ns");
  EXPECT_EQ(o.participant_profile, "p");
  EXPECT_EQ(rest, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(options_from_env().domain_id, 7);
  EXPECT_EQ(options_from_env().ns, "env_ns");
  ::setenv("HQP_DOMAIN_ID", "300", 1);
  EXPECT_THROW(options_from_env(), std::invalid_argument);
  ::unsetenv("HQP_DOMAIN_ID");
  ::unsetenv("HQP_NAMESPACE");
  const char* bad[] = {"prog", "--namespace", "/x"};
  EXPECT_THROW(parse_dds_flags(3, const_cast<char**>(bad), o), std::invalid_argument);
}

TEST(Realtime, FlagsAreTakenOutAndChecked) {
  std::vector<std::string> args{"--stack", "s.json", "--rt-priority", "70", "--mlockall", "--cold"};
  const RealtimeOptions rt = parse_realtime_flags(args);
  EXPECT_EQ(rt.priority, 70);
  EXPECT_TRUE(rt.lock_memory);
  EXPECT_EQ(args, (std::vector<std::string>{"--stack", "s.json", "--cold"}));
  std::vector<std::string> none{"--duration", "1"};
  EXPECT_EQ(parse_realtime_flags(none).priority, 0);
  EXPECT_FALSE(parse_realtime_flags(none).lock_memory);
  for (const char* bad : {"0", "100", "x", "5x", "-3"}) {
    std::vector<std::string> a{"--rt-priority", bad};
    EXPECT_THROW(parse_realtime_flags(a), std::invalid_argument) << bad;
  }
  std::vector<std::string> missing{"--rt-priority"};
  EXPECT_THROW(parse_realtime_flags(missing), std::invalid_argument);
  EXPECT_TRUE(apply_realtime({}));  // nothing asked: nothing changed, nothing refused
}

TEST(Cli, NumbersSpanTheWholeTextAndAreFinite) {
  using namespace hqp::cli;
  EXPECT_EQ(parse_double("0.5"), 0.5);
  EXPECT_EQ(parse_double("-1e-3"), -1e-3);
  for (const char* bad : {"", "x", "0.5m", " 1", "1 ", "nan", "inf", "1e999", "--1"})
    EXPECT_FALSE(parse_double(bad).has_value()) << bad;
  EXPECT_EQ(parse_int("-42"), -42);
  for (const char* bad : {"", "1.5", "1e3", "5x", " 7", "2147483648"})
    EXPECT_FALSE(parse_int(bad).has_value()) << bad;
  try {
    number_arg("--margin", "x");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--margin: expected a number, got 'x'");
  }
  EXPECT_THROW(integer_arg("--steps", "1.5"), std::invalid_argument);
}

// A reason per key, logged once; bounded for keys built from wire data that never repeat.
TEST(LogOnce, EachKeyOnceAndAtMostTheBound) {
  hqp::log::LogOnce once("ignored commands", 3);
  EXPECT_TRUE(once.first("a"));
  EXPECT_FALSE(once.first("a"));
  EXPECT_TRUE(once.first("b"));
  EXPECT_TRUE(once.first("c"));
  testing::internal::CaptureStderr();
  EXPECT_FALSE(once.first("d")) << "past the bound";
  EXPECT_FALSE(once.first("e"));
  const std::string said = testing::internal::GetCapturedStderr();
  EXPECT_NE(said.find("more than 3 distinct reasons for ignored commands: further reasons are not logged"),
            std::string::npos) << said;
  EXPECT_EQ(said.find("more than", said.find("more than") + 1), std::string::npos) << "said once: " << said;
  EXPECT_FALSE(once.first("a")) << "a key seen before stays seen";
}

TEST(Cli, RangesAreCheckedWithOneWording) {
  using namespace hqp::cli;
  EXPECT_EQ(format_number(1e9), "1e9");
  EXPECT_EQ(format_number(1e300), "1e300");
  EXPECT_EQ(format_number(-5), "-5");
  EXPECT_EQ(format_number(0.02), "0.02");
  EXPECT_EQ(format_number(1.5e-7), "1.5e-7");
  EXPECT_EQ(format_number(100000), "100000");
  EXPECT_EQ(format_number(1e6), "1e6");
  EXPECT_EQ(format_number(2500000), "2500000");
  EXPECT_EQ(format_number(4294967297.0), "4294967297");
  EXPECT_EQ(format_number(3e20), "3e20");
  EXPECT_EQ(format_number(0.1 + 0.2), "0.30000000000000004");  // reads back as itself
  EXPECT_EQ(format_number(std::nan("")), "nan");
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_EQ(message([] { require_in("--lease-ms (lease_ms)", 0, above(0, 1e9), "ms"); }),
            "--lease-ms (lease_ms) must be in (0, 1e9] ms, got 0");
  EXPECT_EQ(message([] { require_in("--duration", -1, within(0, 1e9), "s"); }),
            "--duration must be in [0, 1e9] s, got -1");
  EXPECT_EQ(message([] { require_in("x", std::nan(""), within(0, 1)); }), "x must be in [0, 1], got nan");
  EXPECT_EQ(message([] { require_in("x", 2, Interval{0, 2, false, true}); }), "x must be in [0, 2), got 2");
  EXPECT_EQ(message([] { require_in("x", 1e9, above(0, 1e9)); }), "no exception");
  EXPECT_EQ(message([] { require_in("x", 0, within(0, 1e9)); }), "no exception");
  EXPECT_EQ(message([] { require_whole("--max-samples", -3, 0, 1e15); }),
            "--max-samples must be a whole number in [0, 1e15], got -3");
  EXPECT_EQ(message([] { require_whole("--max-samples", 2.5, 0, 1e15); }),
            "--max-samples must be a whole number in [0, 1e15], got 2.5");
  EXPECT_EQ(message([] { require_whole("--max-samples", 7, 0, 1e15); }), "no exception");
}

TEST(Profile, EveryProfileKeepsUdpOnLoopback) {
  for (const char* name : {"hqp_local", "hqp_udp_loopback", "hqp_shm_only"}) {
    SCOPED_TRACE(name);
    DdsOptions o = options_from_env();
    o.participant_profile = name;
    fdds::DomainParticipantQos qos;
    ASSERT_NO_THROW(qos = load_participant_qos(o));
    EXPECT_FALSE(qos.transport().use_builtin_transports);
    for (const auto& t : qos.transport().user_transports) {
      if (auto udp = std::dynamic_pointer_cast<rtps::UDPTransportDescriptor>(t)) {
        EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
      }
    }
    EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod,
              eprosima::fastrtps::Duration_t(0, 500000000));
  }
}

TEST(Profile, RefusesWhatBreaksTheNetworkRule) {
  DdsOptions o = options_from_env();
  o.participant_profile = "no_such_profile";
  EXPECT_THROW(load_participant_qos(o), DdsError);
  o = options_from_env();
  o.profiles_file = "/nonexistent/profiles.xml";
  EXPECT_THROW(load_participant_qos(o), DdsError);

  fdds::DomainParticipantQos builtin;  // Fast DDS defaults: builtin transports on
  EXPECT_THROW(check_transports(builtin), DdsError);
  fdds::DomainParticipantQos open_udp;
  open_udp.transport().use_builtin_transports = false;
  open_udp.transport().user_transports.push_back(std::make_shared<rtps::UDPv4TransportDescriptor>());
  EXPECT_THROW(check_transports(open_udp), DdsError);
}

TEST(Qos, PresetsMatchTheDocumentation) {
  const auto w = stream_writer_qos();
  EXPECT_EQ(w.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(w.history().depth, 1);
  EXPECT_EQ(w.deadline().period, eprosima::fastrtps::Duration_t(0, 20000000));
  EXPECT_EQ(w.liveliness().lease_duration, eprosima::fastrtps::Duration_t(0, 50000000));
  EXPECT_LT(w.liveliness().announcement_period, w.liveliness().lease_duration);
  EXPECT_EQ(stream_reader_qos(kUntimed).deadline().period, eprosima::fastrtps::c_TimeInfinite);
  const auto l = latched_reader_qos();
  EXPECT_EQ(l.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(l.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  // A late joiner's sample comes with the next heartbeat: 100 ms, not Fast DDS's 3 s.
  const auto lw = latched_writer_qos();
  EXPECT_EQ(lw.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(lw.reliable_writer_qos().times.heartbeatPeriod, eprosima::fastrtps::Duration_t(0, 100000000));
}

TEST(Registry, KnowsEveryMessageWithRos2TypeNames) {
  ASSERT_EQ(known_types().size(), 6u);
  EXPECT_EQ(find_known_type("JointState")->wire_name, "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(find_known_type("robot_state")->wire_name, "hqp_msgs::msg::dds_::RobotState_");
  EXPECT_TRUE(find_known_type("ConstraintBlock")->keyed);
  EXPECT_TRUE(find_known_type("TaskTarget")->latched);
  EXPECT_EQ(find_known_type("nothing"), nullptr);
  const std::string j = to_json(samples::constraint_block(3));
  EXPECT_NE(j.find("\"rows\":2"), std::string::npos) << j;
  EXPECT_NE(j.find("null"), std::string::npos) << "infinite bounds print as null: " << j;
}

}  // namespace
