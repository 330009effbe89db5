#include "control_loop.hpp"

#include <cmath>

#include "hqp_dds/log.hpp"
#include "hqp_dds/shutdown.hpp"
#include "hqp_dds/stamp.hpp"
#include "timed_loop.hpp"

namespace hqp::components {
namespace {

void log_change(Drive from, Drive to, const AcceptedCommand& cmd, const RobotStateConfig& cfg, uint64_t seq) {
  switch (to) {
    case Drive::kTracking:
      log::info(from == Drive::kRest || from == Drive::kStale ? "commands resumed" : "tracking commands",
                " (command seq ", cmd.seq, ", state seq ", seq, ")");
      break;
    case Drive::kStale:
      if (cmd.state_seq >= seq) {
        log::warn("command seq ", cmd.seq, " answers state ", cmd.state_seq,
                  ", which this robot_state has not published (another run's): robot brought to rest "
                  "(zero velocity) at state seq ", seq);
      } else {
        log::warn("command seq ", cmd.seq, " answers state ", cmd.state_seq, ", ", seq - cmd.state_seq,
                  " states old, beyond the command age limit of ", cfg.command_max_age_ms,
                  " ms: robot brought to rest (zero velocity) at state seq ", seq);
      }
      break;
    case Drive::kHold:
      log::info("hold command (seq ", cmd.seq, "): zero velocity");
      break;
    case Drive::kRest:
      log::warn("no command for ", cfg.command_timeout_ms, " ms (last seq ", cmd.seq,
                "): robot brought to rest (zero velocity) at state seq ", seq);
      break;
    case Drive::kWaiting:
      break;
  }
}

void fill_joint_state(const msg::RobotState& s, msg::JointState& js) {
  js.header(s.header());
  if (js.name() != s.name()) js.name(s.name());  // names copied once, not every cycle
  js.position(s.position());
  js.velocity(s.velocity());
}

}  // namespace

LoopStats run_control_loop(const RobotStateConfig& cfg, const StateLayout& layout,
                           RobotInterface& robot, const CommandInput& commands,
                           dds::Writer<msg::RobotState>& state_writer,
                           dds::Writer<msg::JointState>* joint_states_writer) {
  const auto period_ns = static_cast<int64_t>(std::llround(1e9 / cfg.rate_hz));
  CommandLimits limits;
  limits.timeout_ns = static_cast<int64_t>(std::llround(cfg.command_timeout_ms * 1e6));  // <= 1e9 ms: main.cpp
  limits.max_age_states = periods_in(cfg.command_max_age_ms, cfg.rate_hz);
  const int64_t stop_ns = cfg.duration_s > 0 ? monotonic_ns() + static_cast<int64_t>(cfg.duration_s * 1e9) : 0;

  // Every buffer sized once: the loop does not allocate.
  AcceptedCommand cmd;
  cmd.v = Eigen::VectorXd::Zero(layout.nv());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(layout.nv());
  JointSpaceState state{Eigen::VectorXd::Zero(layout.nq()), Eigen::VectorXd::Zero(layout.nv())};
  msg::RobotState out;
  out.header().frame_id("world");
  msg::JointState js;

  LoopStats stats;
  Drive drive = Drive::kWaiting;
  uint64_t seq = 0;
  bool logged_miss = false;
  TimedLoop loop(period_ns);
  log::info("loop at ", cfg.rate_hz, " Hz, command timeout ", cfg.command_timeout_ms, " ms, command age limit ",
            cfg.command_max_age_ms, " ms (", limits.max_age_states, " states); waiting for commands (at rest)");
  while (!shutdown_requested() && (stop_ns == 0 || monotonic_ns() < stop_ns)) {
    CommandFacts facts;
    facts.have = commands.latest(cmd);
    facts.hold = cmd.hold;
    facts.since_received_ns = monotonic_ns() - cmd.received_ns;
    facts.state_seq = cmd.state_seq;
    ++seq;  // the state this cycle produces
    const Drive next = choose_drive(drive, facts, seq, limits);
    if (next != drive) {
      if (next == Drive::kRest) ++stats.rest_events;
      if (next == Drive::kStale) ++stats.stale_events;
      log_change(drive, next, cmd, cfg, seq);  // rare: a change, not a cycle
      drive = next;
    }
    if (drive == Drive::kTracking) {
      ++stats.command_age[std::min<uint64_t>(command_age(seq, cmd.state_seq), stats.command_age.size() - 1)];
    }
    robot.write(drive == Drive::kTracking ? cmd.v : zero);
    if (!robot.read(state)) {
      log::error("robot '", robot.name(), "' gives no valid state: stopping");
      stats.robot_fault = true;
      break;
    }
    out.seq(seq);
    out.header().stamp(dds::now_stamp());
    layout.to_message(state.q, state.v, out);
    state_writer.write(out);
    if (joint_states_writer != nullptr && seq % static_cast<uint64_t>(cfg.joint_states_decimation) == 0) {
      fill_joint_state(out, js);
      joint_states_writer->write(js);
    }
    if (loop.wait_next() > 0 && !logged_miss) {
      log::warn("first missed cycle at state seq ", seq, " (the count is reported at exit)");
      logged_miss = true;
    }
  }
  stats.cycles = loop.cycles();
  stats.missed = loop.missed();
  return stats;
}

}  // namespace hqp::components
