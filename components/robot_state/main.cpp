// robot_state: the robot's state on the DDS graph. Simulation mode integrates the commanded
// velocity at a fixed rate; see docs/components.md (flags, config, relay mode for a real robot).
#include <memory>
#include <sstream>

#include "node_command_line.hpp"
#include "hqp_dds/realtime.hpp"
#include "control_loop.hpp"
#include "hqp/geometry/srdf.hpp"
#include "hqp_dds/histogram.hpp"
#include "hqp_dds/log.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/shutdown.hpp"
#include "hqp_dds/topics.hpp"
#include "sim_robot.hpp"

namespace hqp::components {
namespace {

namespace fdds = eprosima::fastdds::dds;

const char* kUsage =
    "usage: robot_state [DDS options] [--config FILE] [options] [--rt-priority N] [--mlockall]\n"
    "  --config FILE              JSON settings (components/config/robot_state_*.json); flags override it\n"
    "  --urdf FILE                robot model\n"
    "  --srdf FILE                SRDF with group_state postures\n"
    "  --posture NAME             initial posture (SRDF group_state), default: neutral\n"
    "  --free-flyer | --fixed-base  floating base (6 velocity variables first) or not\n"
    "  --rate HZ                  loop rate (default 1000, at most 100000)\n"
    "  --command-timeout-ms MS    bring the robot to rest after MS without command (default 20)\n"
    "  --command-max-age-ms MS    apply a command only while the state it answers is at most MS old\n"
    "                             (default 20; keep it <= the joint-limit task's dt)\n"
    "  --joint-states-decimation N  publish the sensor_msgs JointState mirror every N cycles (0: off)\n"
    "  --deadline-ms MS, --lease-ms MS  stream QoS of the state (default 20, 50)\n"
    "  --duration S               stop after S seconds (default: until SIGINT/SIGTERM)\n"
    "  --mode simulation          robot interface (only simulation is built in)\n"
    "Exit status: 0 on a clean stop, 1 on a runtime failure, 2 on bad arguments.\n\n";

void apply_flags(tools::CliArgs& args, RobotStateConfig& cfg) {
  if (auto v = args.value("--urdf")) cfg.urdf = *v;
  if (auto v = args.value("--srdf")) cfg.srdf = *v;
  if (auto v = args.value("--posture")) cfg.initial_posture = *v;
  if (auto v = args.value("--mode")) cfg.mode = *v;
  if (args.flag("--free-flyer")) cfg.free_flyer = true;
  if (args.flag("--fixed-base")) cfg.free_flyer = false;
  cfg.rate_hz = args.number("--rate", cfg.rate_hz);
  cfg.command_timeout_ms = args.number("--command-timeout-ms", cfg.command_timeout_ms);
  cfg.command_max_age_ms = args.number("--command-max-age-ms", cfg.command_max_age_ms);
  cfg.joint_states_decimation = args.integer("--joint-states-decimation", cfg.joint_states_decimation);
  cfg.deadline_ms = args.number("--deadline-ms", cfg.deadline_ms);
  cfg.lease_ms = args.number("--lease-ms", cfg.lease_ms);
  cfg.duration_s = args.number("--duration", cfg.duration_s);
  if (!args.positionals().empty()) throw std::invalid_argument("unexpected argument " + args.positionals()[0]);
  if (cfg.urdf.empty()) throw std::invalid_argument("no URDF (--urdf or \"urdf\" in --config)");
  // Up to 100 kHz (a 10 us period): beyond, the period in ns rounds towards 0 (1e308 Hz: 0 ns).
  using hqp::cli::above;
  using hqp::cli::require_in;
  using hqp::cli::within;
  require_in("--rate (rate_hz)", cfg.rate_hz, above(0, 1e5), "Hz");
  // Every duration in (0, 1e9] ms (durations: [0, 1e9] s), as collision and hqp_solver check
  // theirs: a negative one was taken (a negative --duration ran until a signal), and the bound
  // keeps each one's nanoseconds inside int64 (1e300 ms had become a negative timeout).
  require_in("--command-timeout-ms (command_timeout_ms)", cfg.command_timeout_ms, above(0, 1e9), "ms");
  require_in("--command-max-age-ms (command_max_age_ms)", cfg.command_max_age_ms, above(0, 1e9), "ms");
  // At least one period: a command always answers a state at least one period old.
  if (!(cfg.command_max_age_ms * 1e-3 * cfg.rate_hz >= 1.0 - 1e-9)) {
    std::ostringstream why;
    why << "--command-max-age-ms must be at least one period of the loop (" << 1e3 / cfg.rate_hz << " ms at --rate "
        << cfg.rate_hz << "), got " << cfg.command_max_age_ms;
    throw std::invalid_argument(why.str());
  }
  hqp::cli::require_whole("--joint-states-decimation (joint_states_decimation)", cfg.joint_states_decimation, 0, 1e9);
  require_in("--deadline-ms (deadline_ms)", cfg.deadline_ms, above(0, 1e9), "ms");
  require_in("--lease-ms (lease_ms)", cfg.lease_ms, above(0, 1e9), "ms");
  require_in("--duration (duration_s), 0 until a signal,", cfg.duration_s, within(0, 1e9), "s");
  if (!cfg.initial_posture.empty() && cfg.srdf.empty()) {
    throw std::invalid_argument("--posture needs an SRDF (--srdf)");
  }
}

}  // namespace

int run(int argc, char** argv) {
  log::set_program("robot_state");
  install_shutdown_handlers();
  dds::DdsOptions opts;
  RobotStateConfig cfg;
  dds::RealtimeOptions realtime;
  auto parse_own = [&](tools::CliArgs& args) {
    if (auto file = args.value("--config")) load_robot_state_config(*file, cfg);
    apply_flags(args, cfg);
  };
  const int rc = tools::parse_node_command_line("robot_state", argc, argv, kUsage, opts, realtime, parse_own);
  if (rc >= 0) return rc;

  try {
    if (cfg.mode != "simulation") {
      throw std::runtime_error("mode '" + cfg.mode +
                               "' has no driver in this build; a real robot plugs in as a "
                               "RobotInterface (docs/components.md)");
    }
    const geometry::Model model = geometry::loadModel(cfg.urdf, {cfg.free_flyer});
    Eigen::VectorXd q0 = model.neutralConfiguration();
    if (!cfg.initial_posture.empty()) {
      q0 = geometry::groupStateConfiguration(model, geometry::loadSrdf(cfg.srdf), cfg.initial_posture);
    }
    const StateLayout layout(model);
    log::info("model ", model.name, ": nq ", model.nq, " nv ", model.nv,
              model.free_flyer ? " (free flyer)" : " (fixed base)", ", posture ",
              cfg.initial_posture.empty() ? "neutral" : cfg.initial_posture);
    SimulatedRobot robot(model, q0, 1.0 / cfg.rate_hz);

    const dds::StreamTiming timing = dds::stream_timing_ms(cfg.deadline_ms, cfg.lease_ms);
    CommandInput commands(layout);  // outlives the reader that calls it
    dds::apply_realtime(realtime);  // before the participant: its threads inherit it
    dds::Participant participant(opts, "robot_state");
    dds::Writer<msg::RobotState> state_writer(
        participant, participant.topic_name(dds::topics::robot_state), dds::stream_writer_qos(timing));
    std::unique_ptr<dds::Writer<msg::JointState>> joint_states;
    if (cfg.joint_states_decimation > 0) {
      joint_states = std::make_unique<dds::Writer<msg::JointState>>(
          participant, participant.topic_name(dds::topics::joint_states), dds::stream_writer_qos(timing));
    }
    // Untimed reader: robot_state applies its own command timeout; the QoS deadline would only
    // add a callback per period while no solver runs.
    dds::Reader<msg::JointVelocityCommand> command_reader(
        participant, participant.topic_name(dds::topics::joint_velocity_command),
        dds::stream_reader_qos(dds::kUntimed), &commands, fdds::StatusMask::data_available());
    log::info("publishing ", participant.topic_name(dds::topics::robot_state),
              joint_states ? " and " + participant.topic_name(dds::topics::joint_states) : "",
              ", reading ", participant.topic_name(dds::topics::joint_velocity_command),
              " (domain ", opts.domain_id, ")");

    const LoopStats stats =
        run_control_loop(cfg, layout, robot, commands, state_writer, joint_states.get());
    command_reader.get()->set_listener(nullptr);
    log::info("stopped after ", stats.cycles, " cycles: ", stats.missed, " missed cycle(s), ",
              stats.rest_events, " rest event(s), ", stats.stale_events,
              " stale-command event(s), commands accepted ", commands.accepted(),
              ", refused ", commands.rejected());
    uint64_t tracked = 0;
    for (uint64_t c : stats.command_age) tracked += c;
    if (tracked > 0) {
      // Quantiles of the applied command's age (states since the one it answers).
      auto quantile = [&](double q) {
        return stats::quantileBucket(stats.command_age.data(), stats.command_age.size(), tracked, q);
      };
      size_t max_age = 0;
      for (size_t a = 0; a < stats.command_age.size(); ++a)
        if (stats.command_age[a] > 0) max_age = a;
      log::info("applied command age over ", tracked, " tracking cycles [states, median/p99/max]: ", quantile(0.5),
                "/", quantile(0.99), "/", max_age, max_age + 1 == stats.command_age.size() ? "+" : "");
    }
    return stats.robot_fault ? 1 : 0;
  } catch (const std::exception& e) {
    log::error(e.what());
    return 1;
  }
}

}  // namespace hqp::components

int main(int argc, char** argv) { return hqp::components::run(argc, argv); }
