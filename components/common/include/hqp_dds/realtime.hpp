// Real-time scheduling as a deployment option of every process of the control graph
// (docs/deployment.md, "Real-time scheduling"):
//   --rt-priority N   SCHED_FIFO priority N (1..99) for the process, set before the DDS
//                     participant exists, so every thread Fast DDS creates inherits it
//   --mlockall        mlockall(MCL_CURRENT | MCL_FUTURE): no page faults in the loop
// Neither is fatal when refused (not root, no CAP_SYS_NICE / RLIMIT_RTPRIO, no CAP_IPC_LOCK):
// the process logs one warning naming what was refused and why, and runs with the default
// scheduler. Success is logged too, so a run's logs always say how it was scheduled.
#pragma once

#include <string>
#include <vector>

namespace hqp::dds {

struct RealtimeOptions {
  int priority = 0;          // 0: leave the scheduler alone
  bool lock_memory = false;  // mlockall
};

// Takes --rt-priority N and --mlockall out of `args` (what parse_dds_flags left). Throws
// std::invalid_argument for a missing or out-of-range priority.
RealtimeOptions parse_realtime_flags(std::vector<std::string>& args);
const char* realtime_flags_help();

// Applies the options to the calling process (all its threads created afterwards) and logs the
// outcome (info when set, warning when refused). Returns true if everything asked for was set.
bool apply_realtime(const RealtimeOptions& options);

}  // namespace hqp::dds
