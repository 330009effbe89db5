// hqp-topic echo: one JSON line per sample.
#include <iostream>

#include "hqp_dds/participant.hpp"
#include "hqp_dds/shutdown.hpp"
#include "hqp_dds/wait.hpp"
#include "topic_commands.hpp"
#include "topic_reader.hpp"

namespace hqp::tools {

namespace fdds = eprosima::fastdds::dds;

int topic_echo(const dds::DdsOptions& opts, CliArgs& args) {
  const double count_value = args.number("-n", 0, "--count");
  const double timeout_s = args.number("--timeout", 10.0);
  // A negative count printed forever, 2.5 printed 2, a negative timeout waited forever.
  hqp::cli::require_whole("-n / --count", count_value, 0, 1e15);
  hqp::cli::require_in("--timeout (0 = wait forever)", timeout_s, hqp::cli::within(0, 1e9), "s");
  const long count = static_cast<long>(count_value);
  const auto pos = args.positionals();
  if (pos.size() != 1) throw std::invalid_argument("echo needs one TOPIC");
  const std::string topic = resolve_topic(pos[0], opts.ns);
  const auto timeout = timeout_s > 0 ? std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000))
                                     : std::chrono::milliseconds::max() / 2;

  dds::GraphMonitor graph;
  dds::Participant participant(opts, "hqp-topic", &graph, fdds::StatusMask::none());
  TopicReader reader(participant, graph, topic, timeout, 100);

  long printed = 0;
  auto last = std::chrono::steady_clock::now();
  std::string json;
  fdds::SampleInfo info;
  while (!shutdown_requested() && (count <= 0 || printed < count)) {
    // Short waits so that Ctrl-C is seen; the samples wake it at once.
    if (!dds::wait_for_data(reader.get(), std::chrono::milliseconds(100))) {
      if (std::chrono::steady_clock::now() - last > timeout) {
        std::cerr << "hqp-topic: no sample on " << topic << " for " << timeout_s << " s\n";
        return 1;
      }
      continue;
    }
    while ((count <= 0 || printed < count) && reader.take(&json, &info)) {
      std::cout << json << "\n";
      ++printed;
    }
    std::cout.flush();
    last = std::chrono::steady_clock::now();
  }
  return 0;
}

}  // namespace hqp::tools
