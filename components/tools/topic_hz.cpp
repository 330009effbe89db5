// hqp-topic hz: rate and jitter of the reception times of a topic.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

#include "hqp_dds/participant.hpp"
#include "hqp_dds/shutdown.hpp"
#include "hqp_dds/wait.hpp"
#include "topic_commands.hpp"
#include "topic_reader.hpp"

namespace hqp::tools {

namespace fdds = eprosima::fastdds::dds;

namespace {

// Rate and interval statistics of reception times t (seconds), printed on one line.
void report(const std::vector<double>& t, const char* what) {
  if (t.size() < 2) return;
  std::vector<double> dt(t.size() - 1);
  for (size_t i = 1; i < t.size(); ++i) dt[i - 1] = t[i] - t[i - 1];
  double mean = 0.0;
  for (double d : dt) mean += d;
  mean /= static_cast<double>(dt.size());
  double var = 0.0;
  for (double d : dt) var += (d - mean) * (d - mean);
  const double sd = std::sqrt(var / static_cast<double>(dt.size()));
  const auto [lo, hi] = std::minmax_element(dt.begin(), dt.end());
  std::printf("%s rate %.3f Hz  interval mean %.3f ms  jitter(std) %.3f ms  min %.3f ms  max %.3f ms  n %zu\n",
              what, mean > 0 ? 1.0 / mean : 0.0, mean * 1e3, sd * 1e3, *lo * 1e3, *hi * 1e3, t.size());
  std::fflush(stdout);
}

double seconds(const fdds::SampleInfo& info) {
  const auto& r = info.reception_timestamp;
  if (r.seconds() != 0 || r.nanosec() != 0) return r.seconds() + 1e-9 * r.nanosec();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int topic_hz(const dds::DdsOptions& opts, CliArgs& args) {
  const double window_value = args.number("--window", 100);
  const double samples_value = args.number("--samples", 0);
  const double timeout_s = args.number("--timeout", 10.0);
  // Each was clamped without a word (--window 1 meant 2, --samples -3 never stopping).
  hqp::cli::require_whole("--window", window_value, 2, 1e9);
  hqp::cli::require_whole("--samples (0 = never stop)", samples_value, 0, 1e15);
  hqp::cli::require_in("--timeout (0 = wait forever)", timeout_s, hqp::cli::within(0, 1e9), "s");
  const auto window = static_cast<size_t>(window_value);
  const auto samples = static_cast<size_t>(samples_value);
  const auto pos = args.positionals();
  if (pos.size() != 1) throw std::invalid_argument("hz needs one TOPIC");
  const std::string topic = resolve_topic(pos[0], opts.ns);
  const auto timeout = timeout_s > 0 ? std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000))
                                     : std::chrono::milliseconds::max() / 2;

  dds::GraphMonitor graph;
  dds::Participant participant(opts, "hqp-topic", &graph, fdds::StatusMask::none());
  TopicReader reader(participant, graph, topic, timeout, 1000);

  std::vector<double> win, all;
  auto last = std::chrono::steady_clock::now();
  fdds::SampleInfo info;
  while (!shutdown_requested() && (samples == 0 || all.size() < samples)) {
    if (!dds::wait_for_data(reader.get(), std::chrono::milliseconds(100))) {
      if (std::chrono::steady_clock::now() - last > timeout) {
        std::cerr << "hqp-topic: no sample on " << topic << " for " << timeout_s << " s\n";
        report(all, "total");
        return 1;
      }
      continue;
    }
    while ((samples == 0 || all.size() < samples) && reader.take(nullptr, &info)) {
      const double t = seconds(info);
      win.push_back(t);
      all.push_back(t);
      if (win.size() >= window) {
        report(win, "window");
        win.erase(win.begin(), win.end() - 1);  // the next window starts at this sample
      }
    }
    last = std::chrono::steady_clock::now();
  }
  report(all, "total");
  return 0;
}

}  // namespace hqp::tools
