// The command line of a process on the graph (robot_state, collision, hqp-loop-bench): the DDS
// flags, the real-time flags, then the process's own flags (and configuration file).
#pragma once

#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_args.hpp"
#include "hqp_dds/log.hpp"
#include "hqp_dds/options.hpp"
#include "hqp_dds/realtime.hpp"

namespace hqp::tools {

// Parses argv into opts and realtime, then hands the rest to parse_own(CliArgs&), which reads
// the process's flags and configuration (std::invalid_argument for a bad flag). --help prints
// usage and both flag sets. Returns the exit code when the process must stop: 0 after --help, 2
// for a bad argument (the message names it, "(see --help)") or a configuration that cannot be
// used (logged); -1 to go on.
template <class ParseOwn>
int parse_node_command_line(const char* program, int argc, char** argv, const char* usage, dds::DdsOptions& opts,
                            dds::RealtimeOptions& realtime, ParseOwn&& parse_own) {
  try {
    std::vector<std::string> rest = dds::parse_dds_flags(argc, argv, opts);
    realtime = dds::parse_realtime_flags(rest);
    CliArgs args(rest);
    if (args.flag("--help", "-h")) {
      std::cout << usage << dds::realtime_flags_help() << dds::dds_flags_help();
      return 0;
    }
    parse_own(args);
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": " << e.what() << " (see --help)\n";
    return 2;
  } catch (const std::exception& e) {
    log::error(e.what());
    return 2;
  }
  return -1;
}

}  // namespace hqp::tools
