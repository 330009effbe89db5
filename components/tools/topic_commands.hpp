// The subcommands of hqp-topic. Each returns the process exit code (0 ok, 1 nothing found or
// timeout, 2 usage error) and reads its own options from args.
#pragma once

#include "cli_args.hpp"
#include "hqp_dds/options.hpp"

namespace hqp::tools {

int topic_list(const dds::DdsOptions& opts, CliArgs& args);
int topic_echo(const dds::DdsOptions& opts, CliArgs& args);
int topic_hz(const dds::DdsOptions& opts, CliArgs& args);

}  // namespace hqp::tools
