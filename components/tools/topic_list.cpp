// hqp-topic list: every topic of the domain, from the participant discovery callbacks.
#include <algorithm>
#include <iomanip>
#include <iostream>

#include "hqp_dds/graph.hpp"
#include "hqp_dds/participant.hpp"
#include "hqp_dds/shutdown.hpp"
#include "topic_commands.hpp"
#include "topic_reader.hpp"

namespace hqp::tools {

namespace fdds = eprosima::fastdds::dds;

namespace {

std::chrono::milliseconds ms(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0));
}

void print(const dds::GraphMonitor& graph, bool verbose) {
  for (const dds::TopicInfo& t : graph.topics()) {
    std::cout << std::left << std::setw(40) << t.topic << " " << std::setw(45) << t.type
              << " writers=" << t.writers << " readers=" << t.readers << "\n";
  }
  if (!verbose) return;
  for (const dds::EndpointInfo& e : graph.endpoints()) {
    std::cout << "  " << (e.writer ? "writer " : "reader ") << e.topic << " ["
              << (e.reliable ? "reliable" : "best_effort") << ", "
              << (e.transient_local ? "transient_local" : "volatile") << (e.keyed ? ", keyed" : "")
              << "] participant " << e.participant << "\n";
  }
}

}  // namespace

int topic_list(const dds::DdsOptions& opts, CliArgs& args) {
  const double duration = args.number("--duration", 2.0);
  const auto wait_for = args.value("--wait-for");
  const double timeout = args.number("--timeout", 10.0);
  hqp::cli::require_in("--duration", duration, hqp::cli::within(0, 1e9), "s");
  hqp::cli::require_in("--timeout", timeout, hqp::cli::within(0, 1e9), "s");
  const bool verbose = args.flag("-v", "--verbose");
  if (!args.positionals().empty()) throw std::invalid_argument("list takes no argument");

  dds::GraphMonitor graph;  // outlives the participant that calls it
  dds::Participant participant(opts, "hqp-topic", &graph, fdds::StatusMask::none());
  int rc = 0;
  if (wait_for) {
    // Comma-separated: wait until every one of them is discovered.
    const auto deadline = std::chrono::steady_clock::now() + ms(timeout);
    std::string list = *wait_for + ",";
    for (size_t start = 0, end; (end = list.find(',', start)) != std::string::npos; start = end + 1) {
      if (end == start) continue;
      const std::string topic = resolve_topic(list.substr(start, end - start), opts.ns);
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (!graph.wait_for_topic(topic, std::max(left, std::chrono::milliseconds(0)))) {
        std::cerr << "hqp-topic: " << topic << " not discovered within " << timeout << " s\n";
        rc = 1;
        break;
      }
    }
  } else {
    wait_for_shutdown(ms(duration));
  }
  print(graph, verbose);
  std::cout.flush();
  return rc;
}

}  // namespace hqp::tools
