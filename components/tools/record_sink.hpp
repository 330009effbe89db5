// hqp-record's output: one JSON line per received sample, {"topic", "t" (reception time,
// system clock, s), "data" (hqp_dds/json.hpp)}, written by the DDS threads under a lock.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "hqp_dds/json.hpp"
#include "hqp_dds/log.hpp"

namespace hqp::tools {

class RecordSink {
 public:
  explicit RecordSink(std::FILE* out) : out_(out) {}

  void write(const std::string& topic, const std::string& json);
  void flush();
  uint64_t count() const;
  // The samples of one topic so far, counted with count() under one lock: once no reader
  // writes any more, the topics' counts add up to count().
  uint64_t count(const std::string& topic) const;
  // Until count() >= n or the timeout; returns count() >= n.
  bool wait_count(uint64_t n, std::chrono::milliseconds timeout);

 private:
  std::FILE* out_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  uint64_t count_ = 0;
  std::map<std::string, uint64_t> per_topic_;
};

// The listener of one topic: takes every sample and hands its JSON to the sink, and logs one
// line when a writer of the topic comes, stops asserting its liveliness (killed: within its
// lease) or goes, so that a recording with a gap says why. The reader's StatusMask must include
// subscription_matched and liveliness_changed (hqp_record.cpp).
template <class Msg>
class TopicRecorder : public eprosima::fastdds::dds::DataReaderListener {
 public:
  TopicRecorder(RecordSink& sink, std::string topic) : sink_(sink), topic_(std::move(topic)) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        sink_.write(topic_, dds::to_json(sample_));
      }
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    if (s.current_count_change > 0) log::info(topic_, ": writer matched (", s.current_count, " matched)");
    // A writer that leaves is info, not a warning: hqp-target's writers come and go by design.
    else if (s.current_count_change < 0) log::info(topic_, ": writer gone (", s.current_count, " matched)");
  }
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override {
    // A writer that leaves cleanly is unmatched at once (above); one killed is first not alive.
    if (s.not_alive_count_change > 0)
      log::warn(topic_, ": writer not alive, lost its liveliness (", s.alive_count, " alive)");
  }

 private:
  RecordSink& sink_;
  std::string topic_;
  Msg sample_;
};

}  // namespace hqp::tools
