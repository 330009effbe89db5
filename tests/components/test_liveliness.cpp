// A publisher killed with SIGKILL is noticed by its subscriber through the stream QoS: the
// requested deadline (20 ms) is missed and the liveliness lease (50 ms) expires, long before the
// participant lease would drop the matched count.
#include <gtest/gtest.h>

#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <optional>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "child_process.hpp"
#include "hqp_dds/endpoints.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/topics.hpp"

namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

// Scheduling slack allowed on top of the QoS periods on a loaded 2-core machine
// (HQP_TEST_TIMING_TOLERANCE_MS overrides it).
std::chrono::milliseconds tolerance() {
  const char* v = std::getenv("HQP_TEST_TIMING_TOLERANCE_MS");
  return std::chrono::milliseconds(v != nullptr ? std::atoi(v) : 60);
}

class Events : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    hqp::msg::RobotState s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(m_);
      ++samples_;
      last_sample_ = Clock::now();
      cv_.notify_all();
    }
  }
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus&) override {
    std::lock_guard<std::mutex> lock(m_);
    if (!deadline_missed_ && armed_) deadline_missed_ = Clock::now();
    cv_.notify_all();
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    std::lock_guard<std::mutex> lock(m_);
    if (s.not_alive_count_change > 0 && !liveliness_lost_ && armed_) liveliness_lost_ = Clock::now();
    cv_.notify_all();
  }

  bool wait_samples(int n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, timeout, [&] { return samples_ >= n; });
  }
  // From now on, record the first deadline miss and liveliness loss.
  Clock::time_point arm() {
    std::lock_guard<std::mutex> lock(m_);
    armed_ = true;
    return Clock::now();
  }
  bool wait_both(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, timeout, [&] { return deadline_missed_ && liveliness_lost_; });
  }
  std::optional<Clock::time_point> deadline_missed() { std::lock_guard<std::mutex> l(m_); return deadline_missed_; }
  std::optional<Clock::time_point> liveliness_lost() { std::lock_guard<std::mutex> l(m_); return liveliness_lost_; }
  Clock::time_point last_sample() { std::lock_guard<std::mutex> l(m_); return last_sample_; }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  int samples_ = 0;
  bool armed_ = false;
  Clock::time_point last_sample_;
  std::optional<Clock::time_point> deadline_missed_, liveliness_lost_;
};

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

TEST(Liveliness, KilledPublisherIsNoticedWithinDeadlineAndLease) {
  hqp::dds::DdsOptions opts = hqp::dds::options_from_env();
  opts.domain_id = 82;
  opts.ns = hqp::test::unique_namespace("liveliness");
  const hqp::dds::StreamTiming timing{20ms, 50ms};

  Events events;  // outlives the reader
  {
    hqp::test::ChildProcess pub({HQP_TEST_PUB_EXE, "--domain", std::to_string(opts.domain_id),
                                 "--namespace", opts.ns, "--type", "RobotState", "--rate", "100",
                                 "--deadline-ms", "20", "--lease-ms", "50"});
    hqp::dds::Participant p(opts, "liveliness-test");  // StatusMask::none(): the reader listens
    hqp::dds::Reader<hqp::msg::RobotState> reader(
        p, p.topic_name(hqp::dds::topics::robot_state), hqp::dds::stream_reader_qos(timing), &events);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(events.wait_samples(20, 10s)) << "the publisher does not stream";

    const Clock::time_point armed = events.arm();
    const Clock::time_point killed = Clock::now();
    pub.signal(SIGKILL);
    ASSERT_TRUE(pub.wait(5s).has_value());
    ASSERT_TRUE(events.wait_both(2s)) << "deadline missed: " << events.deadline_missed().has_value()
                                      << ", liveliness lost: " << events.liveliness_lost().has_value();

    const auto last = events.last_sample();
    const auto deadline_at = *events.deadline_missed();
    const auto lost_at = *events.liveliness_lost();
    std::printf("deadline missed %.1f ms after the last sample (%.1f ms after the kill); "
                "liveliness lost %.1f ms after the kill\n",
                ms(deadline_at - last), ms(deadline_at - killed), ms(lost_at - killed));
    EXPECT_GE(deadline_at, armed);
    EXPECT_LE(deadline_at - last, timing.deadline + tolerance());
    EXPECT_LE(lost_at - killed, timing.liveliness_lease + tolerance());
  }
  hqp::test::clean_shm();
}

}  // namespace
