// A tiny logger: one line per important event on stderr, "time program[pid] LEVEL: text".
// Never call it from a real-time path (it formats and locks).
#pragma once

#include <sstream>
#include <string>
#include <string_view>

namespace hqp::log {

enum class Level { debug = 0, info = 1, warn = 2, error = 3 };

// Program name printed on each line (default "hqp"); minimum level (default info, or
// HQP_LOG_LEVEL=debug|info|warn|error read at the first call of set_program).
void set_program(std::string_view name);
void set_level(Level level);
Level level();

void write(Level level, std::string_view text);

template <class... Args>
void print(Level lvl, const Args&... args) {
  if (lvl < level()) return;
  std::ostringstream os;
  (os << ... << args);
  write(lvl, os.str());
}
template <class... Args> void debug(const Args&... a) { print(Level::debug, a...); }
template <class... Args> void info(const Args&... a) { print(Level::info, a...); }
template <class... Args> void warn(const Args&... a) { print(Level::warn, a...); }
template <class... Args> void error(const Args&... a) { print(Level::error, a...); }

}  // namespace hqp::log
