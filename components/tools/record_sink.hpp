// hqp-record's output: one JSON line per received sample, {"topic", "t" (reception time,
// system clock, s), "data" (hqp_dds/json.hpp)}, written by the DDS threads under a lock.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "hqp_dds/json.hpp"

namespace hqp::tools {

class RecordSink {
 public:
  explicit RecordSink(std::FILE* out) : out_(out) {}

  void write(const std::string& topic, const std::string& json);
  void flush();
  uint64_t count() const;
  // Until count() >= n or the timeout; returns count() >= n.
  bool wait_count(uint64_t n, std::chrono::milliseconds timeout);

 private:
  std::FILE* out_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  uint64_t count_ = 0;
};

// The listener of one topic: takes every sample and hands its JSON to the sink.
template <class Msg>
class TopicRecorder : public eprosima::fastdds::dds::DataReaderListener {
 public:
  TopicRecorder(RecordSink& sink, std::string topic) : sink_(sink), topic_(std::move(topic)) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) sink_.write(topic_, dds::to_json(sample_));
    }
  }

 private:
  RecordSink& sink_;
  std::string topic_;
  Msg sample_;
};

}  // namespace hqp::tools
