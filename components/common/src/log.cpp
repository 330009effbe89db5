#include "hqp_dds/log.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <mutex>

namespace hqp::log {
namespace {

std::mutex g_mutex;
std::string g_program = "hqp";
std::atomic<int> g_level{static_cast<int>(Level::info)};

const char* level_name(Level l) {
  switch (l) {
    case Level::debug: return "DEBUG";
    case Level::info: return "INFO";
    case Level::warn: return "WARN";
    case Level::error: return "ERROR";
  }
  return "?";
}

}  // namespace

void set_program(std::string_view name) {
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    g_program = std::string(name);
  }
  if (const char* v = std::getenv("HQP_LOG_LEVEL")) {
    if (!std::strcmp(v, "debug")) set_level(Level::debug);
    else if (!std::strcmp(v, "info")) set_level(Level::info);
    else if (!std::strcmp(v, "warn")) set_level(Level::warn);
    else if (!std::strcmp(v, "error")) set_level(Level::error);
  }
}

void set_level(Level l) { g_level = static_cast<int>(l); }
Level level() { return static_cast<Level>(g_level.load()); }

void write(Level lvl, std::string_view text) {
  const auto now = std::chrono::system_clock::now();
  const std::time_t secs = std::chrono::system_clock::to_time_t(now);
  const long ms = static_cast<long>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm tm{};
  localtime_r(&secs, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%H:%M:%S", &tm);
  char ms_text[8];
  std::snprintf(ms_text, sizeof ms_text, ".%03ld", ms);

  std::lock_guard<std::mutex> lock(g_mutex);
  std::string line;
  line.reserve(text.size() + 64);
  line.append(stamp).append(ms_text).append(" ").append(g_program);
  line.append("[").append(std::to_string(::getpid())).append("] ");
  line.append(level_name(lvl)).append(": ").append(text).append("\n");
  // One write() per line: lines of concurrent processes sharing a log do not interleave.
  const ssize_t ignored = ::write(STDERR_FILENO, line.data(), line.size());
  (void)ignored;
}

}  // namespace hqp::log
