// Typed writers and readers on a Participant. The Participant must outlive them.
//
//   hqp::dds::Writer<hqp::msg::RobotState> w(p, p.topic_name(topics::robot_state),
//                                            stream_writer_qos());
//   w.wait_for_matched(1, 5s);  w.write(state);
#pragma once

#include <chrono>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "hqp_dds/participant.hpp"
#include "hqp_dds/types.hpp"
#include "hqp_dds/wait.hpp"

namespace hqp::dds {

template <class Msg>
class Writer {
 public:
  Writer(Participant& p, const std::string& topic, const fdds::DataWriterQos& qos,
         fdds::DataWriterListener* listener = nullptr,
         const fdds::StatusMask& mask = fdds::StatusMask::all())
      : publisher_(p.publisher()) {
    fdds::Topic* t = p.topic(topic, fdds::TypeSupport(new typename TypeSupportOf<Msg>::type()));
    writer_ = publisher_->create_datawriter(t, qos, listener, mask);
    if (writer_ == nullptr) throw DdsError("cannot create writer on " + topic);
  }
  ~Writer() { publisher_->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(const Msg& m) { return writer_->write(const_cast<Msg*>(&m)); }
  bool wait_for_matched(std::size_t n, std::chrono::milliseconds timeout) {
    return dds::wait_for_matched(writer_, n, timeout);
  }
  fdds::DataWriter* get() const { return writer_; }

 private:
  fdds::Publisher* publisher_;
  fdds::DataWriter* writer_ = nullptr;
};

template <class Msg>
class Reader {
 public:
  Reader(Participant& p, const std::string& topic, const fdds::DataReaderQos& qos,
         fdds::DataReaderListener* listener = nullptr,
         const fdds::StatusMask& mask = fdds::StatusMask::all())
      : subscriber_(p.subscriber()) {
    fdds::Topic* t = p.topic(topic, fdds::TypeSupport(new typename TypeSupportOf<Msg>::type()));
    reader_ = subscriber_->create_datareader(t, qos, listener, mask);
    if (reader_ == nullptr) throw DdsError("cannot create reader on " + topic);
  }
  ~Reader() {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Takes the next valid sample; false when none is left.
  bool take(Msg& m, fdds::SampleInfo* info_out = nullptr) {
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&m, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        if (info_out != nullptr) *info_out = info;
        return true;
      }
    }
    return false;
  }
  bool wait_for_data(std::chrono::milliseconds timeout) { return dds::wait_for_data(reader_, timeout); }
  bool wait_for_matched(std::size_t n, std::chrono::milliseconds timeout) {
    return dds::wait_for_matched(reader_, n, timeout);
  }
  fdds::DataReader* get() const { return reader_; }

 private:
  fdds::Subscriber* subscriber_;
  fdds::DataReader* reader_ = nullptr;
};

}  // namespace hqp::dds
