// Every message type makes a round trip between two processes: this test writes a sample on
// rt/<ns>/ping/<topic>, the hqp_dds_mirror process sends it back on rt/<ns>/pong/<topic>, and
// the received sample must equal the sent one (serialization of every field, both ways).
#include <gtest/gtest.h>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "child_process.hpp"
#include "endpoints_by_type.hpp"
#include "hqp_dds/wait.hpp"

namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
using hqp::dds::KnownType;

constexpr auto kMatchTimeout = 10s;  // >= 4 s: the 2.9.1 discovery race (shared/notes)

class RoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    opts_ = hqp::dds::options_from_env();
    opts_.domain_id = 81;
    opts_.ns = hqp::test::unique_namespace("roundtrip");
    mirror_ = std::make_unique<hqp::test::ChildProcess>(std::vector<std::string>{
        HQP_DDS_MIRROR_EXE, "--domain", std::to_string(opts_.domain_id), "--namespace", opts_.ns});
    participant_ = std::make_unique<hqp::dds::Participant>(opts_, "roundtrip-test");
  }
  void TearDown() override {
    participant_.reset();
    mirror_.reset();
    hqp::test::clean_shm();
  }

  // Writes `sent` until the mirror's copy comes back (best-effort streams: the mirror's writer
  // may match this reader a little after this reader matched it), then takes it into `got`.
  bool round_trip(fdds::DataWriter* w, fdds::DataReader* r, void* sent, void* got) {
    const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
    while (std::chrono::steady_clock::now() < deadline) {
      w->write(sent);
      if (!hqp::dds::wait_for_data(r, 250ms)) continue;
      fdds::SampleInfo info;
      while (r->take_next_sample(got, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) return true;
      }
    }
    return false;
  }

  hqp::dds::DdsOptions opts_;
  std::unique_ptr<hqp::test::ChildProcess> mirror_;
  std::unique_ptr<hqp::dds::Participant> participant_;
};

TEST_F(RoundTrip, EveryKnownTypeComesBackUnchanged) {
  hqp::dds::Participant& p = *participant_;
  uint64_t seq = 1000;
  for (const KnownType& k : hqp::dds::known_types()) {
    SCOPED_TRACE(k.wire_name);
    fdds::DataWriter* w = hqp::test::make_writer(p, k, hqp::test::ping_topic(p, k));
    fdds::DataReader* r = hqp::test::make_reader(p, k, hqp::test::pong_topic(p, k));
    ASSERT_NE(w, nullptr);
    ASSERT_NE(r, nullptr);
    ASSERT_TRUE(hqp::dds::wait_for_matched(w, 1, kMatchTimeout)) << "mirror's reader not matched";
    ASSERT_TRUE(hqp::dds::wait_for_matched(r, 1, kMatchTimeout)) << "mirror's writer not matched";

    std::unique_ptr<fdds::TopicDataType> type(k.make_type());
    void* sent = type->createData();
    void* got = type->createData();
    k.fill_example(sent, ++seq);
    EXPECT_FALSE(k.equal(sent, got));
    ASSERT_TRUE(round_trip(w, r, sent, got)) << "no sample came back";
    EXPECT_TRUE(k.equal(sent, got)) << "sent " << k.to_json(sent) << "\ngot  " << k.to_json(got);
    type->deleteData(sent);
    type->deleteData(got);
  }
}

}  // namespace
