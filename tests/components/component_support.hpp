// Helpers of the robot_state / collision process tests: a child whose stderr goes to a log
// file (to check the logged reasons), and a listener that keeps every received sample so that
// a test can wait, with a timeout, for a condition on the stream.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace hqp::test {

// argv for ChildProcess that runs argv with its stderr appended to log_path (exec: the child's
// pid is the program's, so signals reach it directly).
std::vector<std::string> with_log(const std::vector<std::string>& argv, const std::string& log_path);

// A fresh directory under $TMPDIR (not removed: ctest output may point to its logs).
std::string make_temp_dir(const std::string& prefix);

std::string read_text(const std::string& path);
// Lines of the file that contain `text`.
int count_lines_with(const std::string& path, const std::string& text);

// Keeps every valid sample of a reader; wait() blocks until pred(samples) holds.
template <class Msg>
class Collector : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    Msg m;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      samples_.push_back(m);
      arrival_.push_back(std::chrono::steady_clock::now());
      changed_.notify_all();
    }
  }
  // pred sees the samples received so far (under the lock; keep it short).
  bool wait(const std::function<bool(const std::vector<Msg>&)>& pred, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return pred(samples_); });
  }
  std::vector<Msg> samples() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }
  std::vector<std::chrono::steady_clock::time_point> arrivals() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return arrival_;
  }
  size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_.size();
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Msg> samples_;
  std::vector<std::chrono::steady_clock::time_point> arrival_;
};

}  // namespace hqp::test
