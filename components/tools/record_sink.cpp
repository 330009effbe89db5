#include "record_sink.hpp"

namespace hqp::tools {

void RecordSink::write(const std::string& topic, const std::string& json) {
  const double t = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(out_, "{\"topic\":\"%s\",\"t\":%.6f,\"data\":%s}\n", topic.c_str(), t, json.c_str());
    ++count_;
    ++per_topic_[topic];  // a new node only at a topic's first sample
  }
  changed_.notify_all();
}

void RecordSink::flush() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::fflush(out_);
}

uint64_t RecordSink::count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return count_;
}

uint64_t RecordSink::count(const std::string& topic) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = per_topic_.find(topic);
  return it == per_topic_.end() ? 0 : it->second;
}

bool RecordSink::wait_count(uint64_t n, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return count_ >= n; });
}

}  // namespace hqp::tools
