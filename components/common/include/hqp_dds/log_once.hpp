// One warning per distinct reason, for refusals that repeat at the loop's rate (a bad command,
// state or target at 1 kHz must not flood the log), at most max_keys reasons (hqp_cli/once_keys.hpp:
// keys built from wire data may never repeat); past the bound one line says that further
// reasons are not logged.
#pragma once

#include <cstddef>
#include <string>
#include <utility>

#include "hqp_cli/once_keys.hpp"
#include "hqp_dds/log.hpp"

namespace hqp::log {

class LogOnce {
 public:
  /// what: the refusals counted, for the line at the bound ("ignored commands").
  explicit LogOnce(std::string what, std::size_t max_keys = 256) : what_(std::move(what)), keys_(max_keys) {}

  /// True the first time `key` is seen (the caller then logs its line); false for a key seen
  /// before, and for every new key once max_keys are held (the first of those logs the bound).
  bool first(const std::string& key) {
    bool bound_reached = false;
    const bool is_first = keys_.first(key, bound_reached);
    if (bound_reached)
      warn("more than ", keys_.max_keys(), " distinct reasons for ", what_, ": further reasons are not logged");
    return is_first;
  }

 private:
  std::string what_;
  cli::OnceKeys keys_;
};

}  // namespace hqp::log
