#include "hqp_dds/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "hqp_cli/parse.hpp"
#include "hqp_dds/log.hpp"

namespace hqp::dds {

RealtimeOptions parse_realtime_flags(std::vector<std::string>& args) {
  RealtimeOptions o;
  std::vector<std::string> rest;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--rt-priority") {
      if (i + 1 >= args.size()) throw std::invalid_argument("--rt-priority needs a value (1..99)");
      const std::string& v = args[++i];
      const std::optional<int> p = cli::parse_int(v);
      const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
      if (!p || *p < lo || *p > hi)
        throw std::invalid_argument("--rt-priority: expected an integer in " + std::to_string(lo) + ".." +
                                    std::to_string(hi) + ", got '" + v + "'");
      o.priority = *p;
    } else if (args[i] == "--mlockall") {
      o.lock_memory = true;
    } else {
      rest.push_back(args[i]);
    }
  }
  args.swap(rest);
  return o;
}

const char* realtime_flags_help() {
  return "Real-time options:\n"
         "  --rt-priority N   run with SCHED_FIFO priority N (1..99); logged, and a warning (not an error)\n"
         "                    when refused (needs root, CAP_SYS_NICE or RLIMIT_RTPRIO >= N)\n"
         "  --mlockall        lock all current and future memory (needs CAP_IPC_LOCK or RLIMIT_MEMLOCK)\n";
}

bool apply_realtime(const RealtimeOptions& o) {
  bool ok = true;
  if (o.priority > 0) {
    sched_param sp{};
    sp.sched_priority = o.priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      log::info("real-time scheduling: SCHED_FIFO priority ", o.priority);
    } else {
      const int e = errno;
      log::warn("real-time scheduling NOT set: sched_setscheduler(SCHED_FIFO, ", o.priority, "): ", std::strerror(e),
                e == EPERM ? " (needs root, CAP_SYS_NICE or RLIMIT_RTPRIO >= the priority)" : "",
                "; running with the default scheduler");
      ok = false;
    }
  }
  if (o.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      log::info("memory locked (mlockall)");
    } else {
      const int e = errno;
      log::warn("memory NOT locked: mlockall: ", std::strerror(e),
                " (needs CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK); page faults may delay cycles");
      ok = false;
    }
  }
  return ok;
}

}  // namespace hqp::dds
