// hqp_solver: the whole-body controller process (docs: components/hqp_solver/README.md).
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "hqp_cli/parse.hpp"
#include "hqp_controller/controller.hpp"
#include "hqp_dds/log.hpp"
#include "hqp_dds/options.hpp"
#include "hqp_dds/realtime.hpp"
#include "hqp_dds/shutdown.hpp"
#include "solver_node.hpp"

namespace {

const char* kUsage =
    "usage: hqp_solver [--stack FILE] [--mode latest|synchronous] [--sync-timeout-ms MS]\n"
    "                  [--deadline-ms MS] [--lease-ms MS] [--cold] [--check]\n"
    "                  [--rt-priority N] [--mlockall] [DDS options]\n"
    "\n"
    "Subscribes to rt/<ns>/robot_state, rt/<ns>/constraint_blocks and rt/<ns>/task_targets; on\n"
    "each state solves the stack of FILE and publishes rt/<ns>/joint_velocity_command (state_seq =\n"
    "the state's seq) and rt/<ns>/solver_diagnostics.\n"
    "\n"
    "  --stack FILE          stack definition (default: components/config/talos_stack.json)\n"
    "  --mode M              override the stack's timing.mode: latest (real time) or synchronous\n"
    "                        (wait for the blocks computed from each state; deterministic)\n"
    "  --sync-timeout-ms MS  override timing.sync_timeout_ms (longest wait per state)\n"
    "  --deadline-ms MS      QoS deadline of the stream endpoints (default 20)\n"
    "  --lease-ms MS         QoS liveliness lease of the stream endpoints (default 50)\n"
    "  --cold                no time warm start (each solve from scratch; for comparisons)\n"
    "  --check               load the stack, build it against the model, print it and exit\n"
    "  --help                this text\n";

struct Args {
  std::string stack = HQP_DEFAULT_STACK_FILE;
  std::string mode;
  double sync_timeout_ms = -1;
  double deadline_ms = 20, lease_ms = 50;
  bool cold = false, check = false, help = false;
};

Args parse(const std::vector<std::string>& rest) {
  Args a;
  for (size_t i = 0; i < rest.size(); ++i) {
    const std::string& s = rest[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= rest.size()) throw std::invalid_argument(s + " needs a value");
      return rest[++i];
    };
    if (s == "--stack") a.stack = value();
    else if (s == "--mode") a.mode = value();
    else if (s == "--sync-timeout-ms") a.sync_timeout_ms = hqp::cli::number_arg(s, value());
    else if (s == "--deadline-ms") a.deadline_ms = hqp::cli::number_arg(s, value());
    else if (s == "--lease-ms") a.lease_ms = hqp::cli::number_arg(s, value());
    else if (s == "--cold") a.cold = true;
    else if (s == "--check") a.check = true;
    else if (s == "--help" || s == "-h") a.help = true;
    else throw std::invalid_argument("unknown argument " + s);
  }
  // QoS durations, in microseconds below: (0, 1e9] ms (a negative deadline was taken, and a
  // value beyond a long's microseconds would not convert).
  // --sync-timeout-ms: -1 (not given) or [0, 1e9] ms; -5 was read as "not given".
  if (a.sync_timeout_ms != -1) hqp::cli::require_in("--sync-timeout-ms", a.sync_timeout_ms, hqp::cli::within(0, 1e9), "ms");
  hqp::cli::require_in("--deadline-ms", a.deadline_ms, hqp::cli::above(0, 1e9), "ms");
  hqp::cli::require_in("--lease-ms", a.lease_ms, hqp::cli::above(0, 1e9), "ms");
  return a;
}

void printStack(hqp::controller::Controller& c) {
  const auto& cfg = c.config();
  std::printf("%s: %s, nv %d, control period %g s\n", cfg.file.c_str(), cfg.urdf.c_str(), c.nv(), cfg.control_period);
  for (size_t k = 0; k < cfg.levels.size(); ++k) {
    std::printf("level %zu '%s'\n", k, cfg.levels[k].name.c_str());
    for (const auto& t : cfg.levels[k].tasks) {
      const hqp::controller::Task* task = c.task(t.name);
      if (task != nullptr)
        std::printf("  %-16s %-12s %d rows\n", t.name.c_str(), toString(t.type), task->rows());
      else
        std::printf("  %-16s external     block '%s'%s, deadline %.0f ms\n", t.name.c_str(), t.block_id.c_str(),
                    t.required ? " (required)" : "", t.deadline_s * 1e3);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  hqp::log::set_program("hqp_solver");
  Args args;
  hqp::solver_node::NodeOptions options;
  hqp::dds::RealtimeOptions realtime;
  try {
    std::vector<std::string> rest = hqp::dds::parse_dds_flags(argc, argv, options.dds);
    realtime = hqp::dds::parse_realtime_flags(rest);
    args = parse(rest);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hqp_solver: %s\n%s", e.what(), kUsage);
    return 2;
  }
  if (args.help) {
    std::printf("%s\n%s%s", kUsage, hqp::dds::realtime_flags_help(), hqp::dds::dds_flags_help());
    return 0;
  }
  try {
    hqp::controller::StackConfig stack = hqp::controller::loadStackConfig(args.stack);
    if (args.mode == "latest") stack.timing.mode = hqp::controller::TimingMode::kLatest;
    else if (args.mode == "synchronous") stack.timing.mode = hqp::controller::TimingMode::kSynchronous;
    else if (!args.mode.empty()) throw std::invalid_argument("--mode: expected latest or synchronous");
    if (args.sync_timeout_ms >= 0) stack.timing.sync_timeout_s = args.sync_timeout_ms * 1e-3;
    if (args.cold) stack.solver.time_warm_start = false;
    if (args.check) {
      hqp::controller::Controller c(stack);
      printStack(c);
      return 0;
    }
    options.timing = hqp::dds::stream_timing_ms(args.deadline_ms, args.lease_ms);
    hqp::install_shutdown_handlers();
    hqp::dds::apply_realtime(realtime);  // before the participant: its threads inherit it
    hqp::solver_node::SolverNode node(std::move(stack), options);
    return node.run();
  } catch (const std::exception& e) {
    hqp::log::error(e.what());
    return 1;
  }
}
