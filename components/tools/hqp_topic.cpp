// hqp-topic: list, echo and measure the rate of the topics of any running hqp-dds graph
// (like `ros2 topic`). Usage: hqp-topic --help.
#include <iostream>
#include <stdexcept>

#include "hqp_dds/log.hpp"
#include "hqp_dds/error.hpp"
#include "hqp_dds/shutdown.hpp"
#include "topic_commands.hpp"

namespace {

const char* kUsage =
    "usage: hqp-topic [DDS options] COMMAND [options]\n"
    "\n"
    "commands:\n"
    "  list [--duration S] [--wait-for TOPIC[,TOPIC...]] [--timeout S] [-v]\n"
    "        discover for S seconds (default 2) and print every topic with its type and the\n"
    "        number of writers and readers; --wait-for T1,T2,... stops as soon as all are seen\n"
    "        (exit 1 if not within --timeout, default 10 s); -v: every endpoint and its QoS\n"
    "  echo TOPIC [-n COUNT] [--timeout S]\n"
    "        print each sample as one line of JSON (known types; other types: their size);\n"
    "        stop after COUNT samples; exit 1 if no writer or no sample within --timeout\n"
    "        (default 10 s; 0 = wait forever)\n"
    "  hz TOPIC [--window N] [--samples N] [--timeout S]\n"
    "        print rate and jitter of the reception times every N samples (default 100);\n"
    "        stop after --samples samples (default 0: never); exit 1 if no sample within --timeout\n"
    "        (default 10 s; 0 = wait forever)\n"
    "\n"
    "TOPIC: rt/NS/name (DDS name), /NS/name (ROS 2 name), or name (in --namespace).\n"
    "Ctrl-C stops any command.\n\n";

}  // namespace

int main(int argc, char** argv) {
  hqp::log::set_program("hqp-topic");
  hqp::log::set_level(hqp::log::Level::warn);  // stdout is the output; stderr only for problems
  hqp::install_shutdown_handlers();
  hqp::dds::DdsOptions opts;
  try {
    const std::vector<std::string> rest = hqp::dds::parse_dds_flags(argc, argv, opts);
    // Options before the command are global (only --help); the rest belongs to the command.
    size_t c = 0;
    for (; c < rest.size() && !rest[c].empty() && rest[c][0] == '-'; ++c) {
      if (rest[c] == "--help" || rest[c] == "-h") {
        std::cout << kUsage << hqp::dds::dds_flags_help();
        return 0;
      }
      throw std::invalid_argument("unknown option " + rest[c]);
    }
    if (c == rest.size()) {
      std::cerr << kUsage << hqp::dds::dds_flags_help();
      return 2;
    }
    const std::string command = rest[c];
    hqp::tools::CliArgs sub(std::vector<std::string>(rest.begin() + static_cast<long>(c) + 1, rest.end()));
    if (sub.flag("--help", "-h")) {
      std::cout << kUsage << hqp::dds::dds_flags_help();
      return 0;
    }
    if (command == "list") return hqp::tools::topic_list(opts, sub);
    if (command == "echo") return hqp::tools::topic_echo(opts, sub);
    if (command == "hz") return hqp::tools::topic_hz(opts, sub);
    std::cerr << "hqp-topic: unknown command '" << command << "'\n" << kUsage;
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "hqp-topic: " << e.what() << "\n";
    return 2;
  } catch (const hqp::dds::DdsError& e) {
    std::cerr << "hqp-topic: " << e.what() << "\n";
    return 1;
  }
}
