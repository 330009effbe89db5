// Which external blocks a control cycle may use, and what to do without them (DDS-free, so the
// timing rules are unit-testable; times are seconds of one monotonic clock, given by the caller).
//
// Rules (components/hqp_solver/README.md):
// - Placement: the stack decides. A block of a listed id goes to the level of its external
//   task; if the block names a level itself (level >= 0 or level_name) it must be that level,
//   else it is rejected ("published level ... but the stack places ... at ..."). A block whose
//   id no task lists is rejected, or with "unlisted_blocks": "as_published" goes to the level it
//   names (which must exist).
// - Content: checkBlock() on arrival; a rejected block replaces the slot's previous one (the
//   producer's latest output is bad: an older one would be stale anyway).
// - Timing: latest mode uses a slot's block when its age (now - arrival) is within the slot's
//   deadline; synchronous mode only when it was computed from the current state (state_seq).
//   A producer declared lost (liveliness) is missing until its next sample.
// - A missing, stale or rejected block is left out of the problem. If its task is "required",
//   the cycle's command is a hold (zero velocity).
// - Logs: one line per slot when it becomes unusable and when it is back; one line per distinct
//   (id, kind of rejection).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "hqp_cli/once_keys.hpp"
#include "hqp_controller/controller.hpp"

namespace hqp::controller {

class BlockTracker {
 public:
  // level: severity of a log line (true: warning).
  using LogSink = std::function<void(bool warning, const std::string& line)>;

  BlockTracker(const Controller& controller, LogSink log = {});

  // A block just received at time `now`. Takes its content (swaps buffers with the kept one,
  // so `block` gets back storage to reuse). Returns "" if accepted, otherwise the reason.
  std::string offer(ExternalBlock& block, double now);
  // Liveliness lost for the writer of these ids (or of all, with an empty list).
  void producerLost(const std::vector<std::string>& ids);
  // Whether a task of the stack lists this block id.
  bool listed(const std::string& id) const { return slot_of_id_.count(id) != 0; }

  // Synchronous mode: every listed slot has a sample (accepted or not) computed from `seq` or
  // later, or was declared lost.
  bool readyFor(std::uint64_t state_seq) const;

  struct Cycle {
    ExternalInput input;                 // for Controller::assemble
    bool hold = false;                   // a required block is unusable
    std::string hold_reason;             // "self_collision: stale (35.0 ms > 20.0 ms)"
    std::vector<std::string> rejected;   // "id: reason" of blocks rejected (diagnostics)
    std::vector<std::string> missing;    // "id: why" of listed blocks left out
  };
  // Decides the blocks of the cycle of state `state_seq` at time `now`; `out` keeps its storage.
  void select(double now, TimingMode mode, std::uint64_t state_seq, Cycle& out);

 private:
  struct Slot {
    ExternalSlot config;
    ExternalBlock block;          // the last accepted one
    bool has_block = false;
    double received = 0;          // arrival of `block`
    bool rejected = false;        // the latest sample was rejected
    std::string rejected_reason;
    std::uint64_t last_seq = 0;   // state_seq of the latest sample, accepted or not
    bool lost = false;
    bool usable_logged = true;    // last logged availability (starts "usable": the first miss logs)
    bool ever_usable = false;
  };
  struct Extra {
    int level = -1;
    ExternalBlock block;
    double received = 0;
    std::string rejected_reason;  // non-empty: the latest sample was rejected
  };

  std::string place(const ExternalBlock& b, int configured_level, int& level) const;
  void logOnce(const std::string& id, const BlockProblem& p);
  void log(bool warning, const std::string& line) const {
    if (log_) log_(warning, line);
  }

  const Controller& controller_;
  LogSink log_;
  std::vector<Slot> slots_;
  std::map<std::string, int> slot_of_id_;
  std::map<std::string, Extra> extras_;  // unlisted ids (kept only with as_published or rejected)
  cli::OnceKeys logged_{256};            // "id\nkind" already logged
  double unlisted_deadline_s_;
};

}  // namespace hqp::controller
