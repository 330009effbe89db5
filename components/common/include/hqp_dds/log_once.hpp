// One warning per distinct reason, for refusals that repeat at the loop's rate (a bad command,
// state or target at 1 kHz must not flood the log). Bounded: a key built from wire data (a task
// name, a block id, a joint name) may never repeat, and the set of keys seen would then grow
// by one entry per sample; past the bound one line says that further reasons are not logged.
#pragma once

#include <cstddef>
#include <set>
#include <string>
#include <utility>

#include "hqp_dds/log.hpp"

namespace hqp::log {

class LogOnce {
 public:
  /// what: the refusals counted, for the line at the bound ("ignored commands").
  explicit LogOnce(std::string what, std::size_t max_keys = 256) : what_(std::move(what)), max_keys_(max_keys) {}

  /// True the first time `key` is seen (the caller then logs its line); false for a key seen
  /// before, and for every new key once max_keys are held (the first of those logs the bound).
  bool first(const std::string& key) {
    if (seen_.count(key) != 0) return false;
    if (seen_.size() >= max_keys_) {
      if (!full_) {
        full_ = true;
        warn("more than ", max_keys_, " distinct reasons for ", what_, ": further reasons are not logged");
      }
      return false;
    }
    seen_.insert(key);
    return true;
  }

 private:
  std::string what_;
  std::size_t max_keys_;
  std::set<std::string> seen_;
  bool full_ = false;
};

}  // namespace hqp::log
