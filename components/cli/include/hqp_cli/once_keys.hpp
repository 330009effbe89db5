// The keys of messages logged once per reason, bounded: a key built from wire data (a task
// name, a block id, a joint name) may never repeat, and the set of keys seen would then grow by
// one entry per sample. No logging here: hqp_dds's LogOnce writes to the process log, the
// controller's BlockTracker to its own sink.
#pragma once

#include <cstddef>
#include <set>
#include <string>

namespace hqp::cli {

class OnceKeys {
 public:
  explicit OnceKeys(std::size_t max_keys = 256) : max_keys_(max_keys) {}

  /// True the first time `key` is seen; false for a key seen before, and for every new key once
  /// max_keys are held. bound_reached: true on the one call that first finds the set full (its
  /// caller then says, once, that further reasons are not logged).
  bool first(const std::string& key, bool& bound_reached) {
    bound_reached = false;
    if (seen_.count(key) != 0) return false;
    if (seen_.size() >= max_keys_) {
      bound_reached = !full_;
      full_ = true;
      return false;
    }
    seen_.insert(key);
    return true;
  }
  std::size_t max_keys() const { return max_keys_; }

 private:
  std::size_t max_keys_;
  std::set<std::string> seen_;
  bool full_ = false;
};

}  // namespace hqp::cli
