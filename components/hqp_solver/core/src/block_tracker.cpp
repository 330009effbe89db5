#include "hqp_controller/block_tracker.hpp"

#include <cstdio>
#include <utility>

namespace hqp::controller {

namespace {
std::string ms(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f ms", s * 1e3);
  return buf;
}
}  // namespace

BlockTracker::BlockTracker(const Controller& controller, LogSink log)
    : controller_(controller), log_(std::move(log)),
      unlisted_deadline_s_(controller.config().timing.block_deadline_s) {
  for (const ExternalSlot& s : controller.externals()) {
    slot_of_id_[s.id] = static_cast<int>(slots_.size());
    Slot slot;
    slot.config = s;
    slot.block.J.reserve(static_cast<size_t>(s.max_rows) * static_cast<size_t>(controller.nv()));
    slot.block.lb.reserve(static_cast<size_t>(s.max_rows));
    slot.block.ub.reserve(static_cast<size_t>(s.max_rows));
    slots_.push_back(std::move(slot));
  }
}

std::string BlockTracker::place(const ExternalBlock& b, int configured, int& level) const {
  const StackConfig& cfg = controller_.config();
  const int levels = static_cast<int>(cfg.levels.size());
  int named = -1;  // the level the block names, -2: names one the stack does not have
  if (b.level >= 0) named = b.level < levels ? b.level : -2;
  if (!b.level_name.empty()) {
    const int by_name = cfg.levelIndex(b.level_name);
    if (by_name < 0 || (named >= 0 && named != by_name)) named = -2;
    else named = by_name;
  }
  const std::string said = b.level_name.empty() ? std::to_string(b.level) : "'" + b.level_name + "'";
  if (configured >= 0) {
    level = configured;
    if (named == -1 || named == configured) return "";
    return "published level " + said + " but the stack places '" + b.id + "' at level '" +
           cfg.levels[static_cast<size_t>(configured)].name + "'";
  }
  if (cfg.unlisted != UnlistedBlocks::kAsPublished) return "not in the stack (unlisted_blocks: reject)";
  if (named < 0) return "not in the stack and names no level of it (level " + said + ")";
  level = named;
  return "";
}

void BlockTracker::logOnce(const std::string& id, const BlockProblem& p) {
  // Bounded: a producer that puts a counter in its id would otherwise grow the set and the log
  // by one entry per sample. Past the bound, the rejections are still in the diagnostics.
  bool bound_reached = false;
  if (logged_.first(id + "\n" + p.kind, bound_reached)) log(true, "block '" + id + "' rejected: " + p.text);
  else if (bound_reached)
    log(true, "more than " + std::to_string(logged_.max_keys()) +
                  " kinds of block rejection logged (distinct ids x reasons): further ones are not logged "
                  "(each cycle's diagnostics still list them in rejected_blocks)");
}

std::string BlockTracker::offer(ExternalBlock& b, double now) {
  auto it = slot_of_id_.find(b.id);
  Slot* slot = it == slot_of_id_.end() ? nullptr : &slots_[static_cast<size_t>(it->second)];
  int level = -1;
  BlockProblem problem;
  const std::string where = place(b, slot != nullptr ? slot->config.level : -1, level);
  if (!where.empty()) problem = {where.substr(0, where.find(" '")), where};
  if (problem.empty()) problem = checkBlock(b, controller_.nv());
  if (!problem.empty()) logOnce(b.id, problem);

  if (slot != nullptr) {
    slot->last_seq = b.state_seq;
    slot->lost = false;
    slot->rejected = !problem.empty();
    slot->rejected_reason = problem.text;
    if (problem.empty()) {
      std::swap(slot->block, b);
      slot->has_block = true;
      slot->received = now;
    }
    return problem.text;
  }
  Extra& e = extras_[b.id];
  e.rejected_reason = problem.text;
  e.received = now;
  if (problem.empty()) {
    e.level = level;
    std::swap(e.block, b);
  }
  return problem.text;
}

void BlockTracker::producerLost(const std::vector<std::string>& ids) {
  for (Slot& s : slots_) {
    bool hit = ids.empty();
    for (const std::string& id : ids) hit = hit || id == s.config.id;
    if (hit) s.lost = true;
  }
  for (const std::string& id : ids) extras_.erase(id);
  if (ids.empty()) extras_.clear();
}

bool BlockTracker::readyFor(std::uint64_t seq) const {
  for (const Slot& s : slots_)
    if (!s.lost && s.last_seq < seq) return false;
  return true;
}

void BlockTracker::select(double now, TimingMode mode, std::uint64_t seq, Cycle& out) {
  out.input.slots.assign(slots_.size(), nullptr);
  out.input.extras.clear();
  out.hold = false;
  out.hold_reason.clear();
  out.rejected.clear();
  out.missing.clear();
  for (Slot& s : slots_) {
    std::string why;
    if (s.rejected) {
      why = "rejected: " + s.rejected_reason;
      out.rejected.push_back(s.config.id + ": " + s.rejected_reason);
    } else if (s.lost) {
      why = "producer lost (liveliness)";
    } else if (!s.has_block) {
      why = "no block received yet";
    } else if (mode == TimingMode::kSynchronous && s.block.state_seq != seq) {
      why = "no block for state " + std::to_string(seq) + " (newest from state " + std::to_string(s.block.state_seq) + ")";
    } else if (mode == TimingMode::kLatest && now - s.received > s.config.deadline_s) {
      why = "stale (" + ms(now - s.received) + " > " + ms(s.config.deadline_s) + ")";
    } else if (mode == TimingMode::kLatest && seq > s.block.state_seq &&
               static_cast<double>(seq - s.block.state_seq) * controller_.config().control_period > s.config.deadline_s) {
      // A block that arrived just now may still describe an old state (its producer
      // lagged): its age counts from the state it was computed from, one control
      // period per state.
      const std::uint64_t lag = seq - s.block.state_seq;
      why = "stale (computed from state " + std::to_string(s.block.state_seq) + ", " + std::to_string(lag) +
            " states = " + ms(static_cast<double>(lag) * controller_.config().control_period) + " before this one > " +
            ms(s.config.deadline_s) + ")";
    }
    const bool usable = why.empty();
    if (usable) {
      out.input.slots[static_cast<size_t>(&s - slots_.data())] = &s.block;
    } else {
      out.missing.push_back(s.config.id + ": " + why);
      if (s.config.required && !out.hold) {
        out.hold = true;
        out.hold_reason = s.config.id + ": " + why;
      }
    }
    if (usable != s.usable_logged) {  // log transitions only, not every cycle
      s.usable_logged = usable;
      if (usable) {
        log(false, "block '" + s.config.id + "' usable again" + (s.config.required ? ": commands resume" : ""));
      } else {
        log(true, "block '" + s.config.id + "' unusable (" + why + "); solving without it" +
                      (s.config.required ? ", holding (required)" : ""));
      }
    }
    s.ever_usable = s.ever_usable || usable;
  }
  for (auto it = extras_.begin(); it != extras_.end();) {
    Extra& e = it->second;
    if (now - e.received > unlisted_deadline_s_) {  // forgotten once older than the deadline
      it = extras_.erase(it);
      continue;
    }
    if (!e.rejected_reason.empty()) out.rejected.push_back(it->first + ": " + e.rejected_reason);
    else if (mode == TimingMode::kLatest || e.block.state_seq == seq) out.input.extras.emplace_back(e.level, &e.block);
    ++it;
  }
}

}  // namespace hqp::controller
