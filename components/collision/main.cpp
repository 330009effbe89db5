// collision: self-collision and obstacle distance inequalities (velocity dampers) of the robot
// state, published as one constraint block for a configured priority level. docs/components.md.

#include "node_command_line.hpp"
#include "hqp_dds/realtime.hpp"
#include "collision_config.hpp"
#include "collision_node.hpp"
#include "hqp/geometry/srdf.hpp"
#include "hqp_dds/log.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/shutdown.hpp"
#include "hqp_dds/topics.hpp"

namespace hqp::components {
namespace {

namespace fdds = eprosima::fastdds::dds;

const char* kUsage =
    "usage: collision [DDS options] [--config FILE] [options] [--rt-priority N] [--mlockall]\n"
    "  --config FILE         JSON settings (components/config/collision_*.json); flags override it\n"
    "  --urdf FILE           robot model (collision geometry from its <collision> elements)\n"
    "  --srdf FILE           disabled collision pairs\n"
    "  --obstacles FILE      world obstacles (JSON, geometry/collision_model.hpp)\n"
    "  --free-flyer | --fixed-base\n"
    "  --id ID               block id, the key on constraint_blocks (default self_collision)\n"
    "  --level L             priority level: an index (0 = highest) or a level name of the stack\n"
    "  --d-i M, --d-s M      influence and security distances [m] (default 0.05, 0.005)\n"
    "  --xi V                damper gain [m/s] (default 1)\n"
    "  --d-inc M             inclusion distance [m], >= d_i: pairs closer than it get a damper\n"
    "                        row (looser beyond d_i), for the blocks the solver uses late\n"
    "                        (default 0.19)\n"
    "  --damper-rows plane|witness  supporting-plane rows, several per pair where the closest\n"
    "                        features are not unique (default), or one J_d row per pair\n"
    "  --max-rows-per-pair N plane rows: at most N per pair (default 4)\n"
    "  --deadline-ms MS, --lease-ms MS  stream QoS (default 20, 50)\n"
    "  --duration S          stop after S seconds (default: until SIGINT/SIGTERM)\n"
    "Exit status: 0 on a clean stop, 1 on a runtime failure, 2 on bad arguments.\n\n";

void apply_flags(tools::CliArgs& args, CollisionConfig& cfg) {
  if (auto v = args.value("--urdf")) cfg.urdf = *v;
  if (auto v = args.value("--srdf")) cfg.srdf = *v;
  if (auto v = args.value("--obstacles")) cfg.obstacles = *v;
  if (auto v = args.value("--id")) cfg.block_id = *v;
  if (auto v = args.value("--level")) set_level(cfg, *v);
  if (args.flag("--free-flyer")) cfg.free_flyer = true;
  if (args.flag("--fixed-base")) cfg.free_flyer = false;
  cfg.damper.d_i = args.number("--d-i", cfg.damper.d_i);
  cfg.damper.d_s = args.number("--d-s", cfg.damper.d_s);
  cfg.damper.xi = args.number("--xi", cfg.damper.xi);
  cfg.damper.d_inc = args.number("--d-inc", cfg.damper.d_inc);
  if (auto v = args.value("--damper-rows")) set_damper_rows(cfg, *v);
  cfg.plane.max_rows_per_pair = args.integer("--max-rows-per-pair", cfg.plane.max_rows_per_pair);
  cfg.deadline_ms = args.number("--deadline-ms", cfg.deadline_ms);
  cfg.lease_ms = args.number("--lease-ms", cfg.lease_ms);
  cfg.duration_s = args.number("--duration", cfg.duration_s);
  if (!args.positionals().empty()) throw std::invalid_argument("unexpected argument " + args.positionals()[0]);
  check_collision_config(cfg);
}

}  // namespace

int run(int argc, char** argv) {
  log::set_program("collision");
  install_shutdown_handlers();
  dds::DdsOptions opts;
  CollisionConfig cfg;
  dds::RealtimeOptions realtime;
  auto parse_own = [&](tools::CliArgs& args) {
    if (auto file = args.value("--config")) load_collision_config(*file, cfg);
    apply_flags(args, cfg);
  };
  const int rc = tools::parse_node_command_line("collision", argc, argv, kUsage, opts, realtime, parse_own);
  if (rc >= 0) return rc;

  try {
    const geometry::Model model = geometry::loadModel(cfg.urdf, {cfg.free_flyer});
    geometry::CollisionModel collision = geometry::loadCollisionModel(model, cfg.urdf);
    const size_t all_pairs = collision.pairs.size();
    int removed = 0;
    if (!cfg.srdf.empty()) removed = geometry::removeDisabledPairs(model, collision, geometry::loadSrdf(cfg.srdf));
    int obstacles = 0;
    if (!cfg.obstacles.empty()) obstacles = geometry::loadObstacles(collision, cfg.obstacles);
    log::info("model ", model.name, ": nv ", model.nv, ", ", collision.bodies.size(), " bodies, ",
              all_pairs, " self pairs, ", removed, " disabled by the SRDF, ", obstacles,
              " obstacle(s); ", collision.pairs.size(), " pairs checked");
    DamperBlockBuilder builder(model, collision, cfg.damper, {cfg.block_id, cfg.level, cfg.level_name},
                               DamperRows{cfg.plane_rows, cfg.plane});

    const dds::StreamTiming timing = dds::stream_timing_ms(cfg.deadline_ms, cfg.lease_ms);
    dds::apply_realtime(realtime);  // before the participant: its threads inherit it
    dds::Participant participant(opts, "collision");
    dds::Writer<msg::ConstraintBlock> writer(
        participant, participant.topic_name(dds::topics::constraint_blocks), dds::stream_writer_qos(timing));
    CollisionNode node(builder, writer);
    node.start();
    {
      dds::Reader<msg::RobotState> reader(
          participant, participant.topic_name(dds::topics::robot_state), dds::stream_reader_qos(timing),
          &node, fdds::StatusMask::data_available() << fdds::StatusMask::requested_deadline_missed());
      log::info("block '", cfg.block_id, "' at level ",
                cfg.level >= 0 ? std::to_string(cfg.level) : "'" + cfg.level_name + "'", " (d_i ",
                cfg.damper.d_i, " m, d_s ", cfg.damper.d_s, " m, xi ", cfg.damper.xi, " m/s, rows up to d_inc ",
                cfg.damper.d_inc, " m; ",
                cfg.plane_rows ? "plane rows, at most " + std::to_string(cfg.plane.max_rows_per_pair) + " per pair"
                               : std::string("witness rows, one per pair"),
                ", up to ", builder.row_capacity(), " rows) on ",
                participant.topic_name(dds::topics::constraint_blocks), ", domain ", opts.domain_id);
      if (cfg.duration_s > 0) {
        wait_for_shutdown(std::chrono::milliseconds(static_cast<long long>(cfg.duration_s * 1000)));
      } else {
        while (!wait_for_shutdown(std::chrono::hours(1))) {
        }
      }
      reader.get()->set_listener(nullptr);  // no callback into node once it stops
    }
    node.stop();
    const CollisionStats s = node.stats();
    log::info("stopped: ", s.received, " state(s) received, ", s.published, " block(s) published, ",
              s.superseded, " superseded, ", s.refused, " refused; max compute ", s.max_compute_ms, " ms, at most ",
              s.max_rows, " row(s), ", s.max_included_pairs, " pair(s) within d_inc, ", s.max_active_pairs,
              " within d_i; ", s.recomputed_distances, " distance(s) recomputed by the certified GJK, ",
              s.uncertified_distances, " uncertified");
    return 0;
  } catch (const std::exception& e) {
    log::error(e.what());
    return 1;
  }
}

}  // namespace hqp::components

int main(int argc, char** argv) { return hqp::components::run(argc, argv); }
