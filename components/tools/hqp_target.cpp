// hqp-target: publishes one TaskTarget (latched QoS: a solver that starts later still gets it)
// from the command line, then keeps the writer alive (a latched sample lives with its writer)
// until SIGINT/SIGTERM or --duration, or exits once --wait-matched readers acknowledged it.
// With --alternate-position and --every, the same writer switches the position target between
// two points (a reach scenario, launch_scripts/bench_loop.sh): one participant for the whole run,
// where a new hqp-target per target would make every process of the graph discover a new
// participant each time.
#include <array>
#include <cmath>
#include <iostream>
#include <sstream>
#include <vector>

#include "cli_args.hpp"
#include "hqp_dds/endpoints.hpp"
#include "hqp_dds/log.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/shutdown.hpp"
#include "hqp_dds/stamp.hpp"
#include "hqp_dds/topics.hpp"

namespace hqp::tools {
namespace {

const char* kUsage =
    "usage: hqp-target [DDS options] --task NAME [--position X,Y,Z] [--orientation X,Y,Z,W]\n"
    "                  [--values V1,V2,...] [options]\n"
    "  --task NAME         task name of the solver's stack (the instance key)\n"
    "  --kind K            position | orientation | pose | values (default: from what is given)\n"
    "  --position X,Y,Z    target position [m]\n"
    "  --orientation X,Y,Z,W  target orientation (unit quaternion)\n"
    "  --values V,...      vector target (posture, CoM, ...)\n"
    "  --frame F           frame the target is expressed in (default: world)\n"
    "  --wait-matched N    exit 0 once N readers matched and acknowledged the sample\n"
    "  --timeout S         for --wait-matched (default 10; exit 1 when it expires)\n"
    "  --duration S        otherwise, keep the writer S seconds (default: until SIGINT/SIGTERM)\n"
    "  --alternate-position X,Y,Z  with --every: switch the position between --position and this\n"
    "  --every S           the switching period (with --alternate-position; not with --wait-matched)\n\n";

std::vector<double> numbers(const std::string& list, const std::string& flag) {
  std::vector<double> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    out.push_back(hqp::cli::number_arg(flag, item));
  }
  return out;
}

int32_t kind_of(const std::string& k) {
  if (k == "position") return msg::kPosition;
  if (k == "orientation") return msg::kOrientation;
  if (k == "pose") return msg::kPose;
  if (k == "values") return msg::kValues;
  throw std::invalid_argument("unknown kind " + k);
}

msg::TaskTarget make_target(CliArgs& args) {
  msg::TaskTarget t;
  t.task(args.value("--task").value_or(""));
  if (t.task().empty()) throw std::invalid_argument("--task is required");
  t.header().frame_id(args.value("--frame").value_or(""));
  t.header().stamp(dds::now_stamp());
  t.pose().orientation().w(1.0);
  const auto position = args.value("--position");
  const auto orientation = args.value("--orientation");
  const auto values = args.value("--values");
  if (position) {
    const auto p = numbers(*position, "--position");
    if (p.size() != 3) throw std::invalid_argument("--position needs 3 values");
    t.pose().position().x(p[0]); t.pose().position().y(p[1]); t.pose().position().z(p[2]);
  }
  if (orientation) {
    const auto o = numbers(*orientation, "--orientation");
    if (o.size() != 4) throw std::invalid_argument("--orientation needs 4 values (x,y,z,w)");
    const double n2 = o[0] * o[0] + o[1] * o[1] + o[2] * o[2] + o[3] * o[3];
    if (std::abs(n2 - 1.0) > 1e-6) throw std::invalid_argument("--orientation is not a unit quaternion");
    t.pose().orientation().x(o[0]); t.pose().orientation().y(o[1]);
    t.pose().orientation().z(o[2]); t.pose().orientation().w(o[3]);
  }
  if (values) t.values(numbers(*values, "--values"));
  const auto kind = args.value("--kind");
  if (kind) {
    t.kind(kind_of(*kind));
  } else if (values && !position && !orientation) {
    t.kind(msg::kValues);
  } else if (position && orientation) {
    t.kind(msg::kPose);
  } else if (position) {
    t.kind(msg::kPosition);
  } else if (orientation) {
    t.kind(msg::kOrientation);
  } else {
    throw std::invalid_argument("give --position, --orientation or --values");
  }
  // The kind must have its data: no silent default target.
  if ((t.kind() == msg::kPosition || t.kind() == msg::kPose) && !position) throw std::invalid_argument("kind needs --position");
  if ((t.kind() == msg::kOrientation || t.kind() == msg::kPose) && !orientation) throw std::invalid_argument("kind needs --orientation");
  if (t.kind() == msg::kValues && !values) throw std::invalid_argument("kind values needs --values");
  return t;
}

}  // namespace

int run(int argc, char** argv) {
  log::set_program("hqp-target");
  install_shutdown_handlers();
  dds::DdsOptions opts;
  msg::TaskTarget target;
  size_t wait_matched = 0;
  double timeout_s = 10, duration_s = 0, every_s = 0;
  std::vector<double> alternate;  // the second position, with --every
  try {
    CliArgs args(dds::parse_dds_flags(argc, argv, opts));
    if (args.flag("--help", "-h")) {
      std::cout << kUsage << dds::dds_flags_help();
      return 0;
    }
    const auto alternate_text = args.value("--alternate-position");
    const auto every_text = args.value("--every");
    target = make_target(args);
    if (alternate_text || every_text) {
      if (!alternate_text) throw std::invalid_argument("--every needs --alternate-position");
      if (!every_text) throw std::invalid_argument("--alternate-position needs --every");
      every_s = hqp::cli::number_arg("--every", *every_text);
      if (target.kind() != msg::kPosition && target.kind() != msg::kPose)
        throw std::invalid_argument("--alternate-position needs a position target (--position)");
      alternate = numbers(*alternate_text, "--alternate-position");
      if (alternate.size() != 3) throw std::invalid_argument("--alternate-position needs 3 values");
      hqp::cli::require_in("--every", every_s, hqp::cli::above(0, 1e6), "s");
    }
    const double wait_matched_value = args.number("--wait-matched", 0);
    timeout_s = args.number("--timeout", 10);
    duration_s = args.number("--duration", 0);
    // A negative --duration kept the writer until a signal; a negative count wrapped around.
    hqp::cli::require_whole("--wait-matched", wait_matched_value, 0, 1e6);
    hqp::cli::require_in("--timeout", timeout_s, hqp::cli::above(0, 1e9), "s");
    hqp::cli::require_in("--duration", duration_s, hqp::cli::within(0, 1e9), "s");
    wait_matched = static_cast<size_t>(wait_matched_value);
    if (wait_matched > 0 && every_s > 0) throw std::invalid_argument("--every does not go with --wait-matched");
    if (!args.positionals().empty()) throw std::invalid_argument("unexpected argument " + args.positionals()[0]);
  } catch (const std::invalid_argument& e) {
    std::cerr << "hqp-target: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    dds::Participant participant(opts, "hqp-target");
    dds::Writer<msg::TaskTarget> writer(participant, participant.topic_name(dds::topics::task_targets),
                                        dds::latched_writer_qos());
    writer.write(target);
    log::info("target '", target.task(), "' (kind ", target.kind(), ") on ",
              participant.topic_name(dds::topics::task_targets));
    const auto timeout = std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000));
    if (wait_matched > 0) {
      if (!writer.wait_for_matched(wait_matched, timeout) ||
          writer.get()->wait_for_acknowledgments(dds::to_duration(timeout)) !=
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        log::error("target not acknowledged by ", wait_matched, " reader(s) within ", timeout_s, " s");
        return 1;
      }
      log::info("acknowledged by ", wait_matched, " reader(s)");
      return 0;
    }
    if (every_s > 0) {
      // Switch every every_s until a signal or --duration; one log line at the end.
      using clock = std::chrono::steady_clock;
      const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(every_s));
      const auto end = duration_s > 0
                           ? clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(duration_s))
                           : clock::time_point::max();
      std::array<double, 3> other = {alternate[0], alternate[1], alternate[2]};
      size_t published = 1;
      for (auto next = clock::now() + period; next < end; next += period) {
        if (wait_for_shutdown(std::chrono::duration_cast<std::chrono::milliseconds>(next - clock::now()))) break;
        auto& p = target.pose().position();
        const std::array<double, 3> current = {p.x(), p.y(), p.z()};
        p.x(other[0]);
        p.y(other[1]);
        p.z(other[2]);
        other = current;
        target.header().stamp(dds::now_stamp());
        writer.write(target);
        ++published;
      }
      if (duration_s > 0 && !shutdown_requested())  // the rest of --duration after the last switch
        wait_for_shutdown(std::chrono::duration_cast<std::chrono::milliseconds>(end - clock::now()));
      log::info("published ", published, " targets, switching every ", every_s, " s");
    } else if (duration_s > 0) {
      wait_for_shutdown(std::chrono::milliseconds(static_cast<long long>(duration_s * 1000)));
    } else {
      while (!wait_for_shutdown(std::chrono::hours(1))) {
      }
    }
    return 0;
  } catch (const std::exception& e) {
    log::error(e.what());
    return 1;
  }
}

}  // namespace hqp::tools

int main(int argc, char** argv) { return hqp::tools::run(argc, argv); }
