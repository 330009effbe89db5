// hqp-record: writes the graph's control topics to a JSONL file (one line per sample, with the
// topic and the reception time) until SIGINT/SIGTERM, --duration or --max-samples; for plots
// and integration tests.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "cli_args.hpp"
#include "hqp_dds/endpoints.hpp"
#include "hqp_dds/log.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/shutdown.hpp"
#include "hqp_dds/topics.hpp"
#include "record_sink.hpp"

namespace hqp::tools {
namespace {

namespace fdds = eprosima::fastdds::dds;

const char* kUsage =
    "usage: hqp-record [DDS options] --output FILE [options]\n"
    "  --output FILE      JSONL output ('-' = stdout)\n"
    "  --topics LIST      comma-separated base names (default robot_state,joint_velocity_command,\n"
    "                     solver_diagnostics,constraint_blocks,task_targets)\n"
    "  --duration S       stop after S seconds (default: until SIGINT/SIGTERM)\n"
    "  --max-samples N    stop after N samples in all; with --duration, exit 1 if fewer came\n"
    "Each line: {\"topic\": base name, \"t\": reception time [s, system clock], \"data\": sample}.\n"
    "Stream topics are read without deadline (they match every writer), task_targets latched.\n\n";

// A reader and its listener, kept alive together.
struct Recording {
  virtual ~Recording() = default;
};
template <class Msg>
struct TypedRecording : Recording {
  TypedRecording(dds::Participant& p, RecordSink& sink, const std::string& base, const fdds::DataReaderQos& qos)
      : listener(sink, base),
        reader(p, p.topic_name(base), qos, &listener,
               fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched()
                                                  << fdds::StatusMask::liveliness_changed()) {}
  ~TypedRecording() override { reader.get()->set_listener(nullptr); }
  TopicRecorder<Msg> listener;
  dds::Reader<Msg> reader;
};

std::unique_ptr<Recording> make_recording(dds::Participant& p, RecordSink& sink, const std::string& base) {
  const auto stream = dds::stream_reader_qos(dds::kUntimed);
  if (base == dds::topics::robot_state) return std::make_unique<TypedRecording<msg::RobotState>>(p, sink, base, stream);
  if (base == dds::topics::joint_states) return std::make_unique<TypedRecording<msg::JointState>>(p, sink, base, stream);
  if (base == dds::topics::joint_velocity_command)
    return std::make_unique<TypedRecording<msg::JointVelocityCommand>>(p, sink, base, stream);
  if (base == dds::topics::solver_diagnostics)
    return std::make_unique<TypedRecording<msg::SolverDiagnostics>>(p, sink, base, stream);
  if (base == dds::topics::constraint_blocks)
    return std::make_unique<TypedRecording<msg::ConstraintBlock>>(p, sink, base, stream);
  if (base == dds::topics::task_targets)
    return std::make_unique<TypedRecording<msg::TaskTarget>>(p, sink, base, dds::latched_reader_qos(100));
  throw std::invalid_argument("unknown topic " + base);
}

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

int run(int argc, char** argv) {
  log::set_program("hqp-record");
  install_shutdown_handlers();
  dds::DdsOptions opts;
  std::string output;
  std::vector<std::string> topics;
  double duration_s = 0;
  uint64_t max_samples = 0;
  try {
    CliArgs args(dds::parse_dds_flags(argc, argv, opts));
    if (args.flag("--help", "-h")) {
      std::cout << kUsage << dds::dds_flags_help();
      return 0;
    }
    output = args.value("--output", "-o").value_or("");
    topics = split(args.value("--topics").value_or(
        "robot_state,joint_velocity_command,solver_diagnostics,constraint_blocks,task_targets"));
    duration_s = args.number("--duration", 0);
    const double max_samples_value = args.number("--max-samples", 0);
    // A negative --duration ran until a signal, a negative --max-samples wrapped to a huge count.
    hqp::cli::require_in("--duration", duration_s, hqp::cli::within(0, 1e9), "s");
    hqp::cli::require_whole("--max-samples", max_samples_value, 0, 1e15);
    max_samples = static_cast<uint64_t>(max_samples_value);
    if (!args.positionals().empty()) throw std::invalid_argument("unexpected argument " + args.positionals()[0]);
    if (output.empty()) throw std::invalid_argument("--output is required");
    if (topics.empty()) throw std::invalid_argument("no topic to record");
  } catch (const std::invalid_argument& e) {
    std::cerr << "hqp-record: " << e.what() << " (see --help)\n";
    return 2;
  }

  std::FILE* out = output == "-" ? stdout : std::fopen(output.c_str(), "w");
  if (out == nullptr) {
    log::error("cannot write ", output);
    return 1;
  }
  int rc = 0;
  try {
    RecordSink sink(out);
    dds::Participant participant(opts, "hqp-record");
    std::vector<std::unique_ptr<Recording>> recordings;
    for (const std::string& t : topics) recordings.push_back(make_recording(participant, sink, t));
    log::info("recording ", topics.size(), " topic(s) of domain ", opts.domain_id, " to ", output);

    using namespace std::chrono;
    const auto start = steady_clock::now();
    const auto stop_at = duration_s > 0 ? start + duration_cast<steady_clock::duration>(duration<double>(duration_s))
                                      : steady_clock::time_point::max();
    // Wake every 100 ms to flush, so that a reader of the file (tail -f) sees recent lines.
    while (!shutdown_requested() && steady_clock::now() < stop_at) {
      const auto left = stop_at - steady_clock::now();
      const auto step = std::min<steady_clock::duration>(left, milliseconds(100));
      if (max_samples > 0) {
        if (sink.wait_count(max_samples, duration_cast<milliseconds>(step))) break;
      } else {
        wait_for_shutdown(duration_cast<milliseconds>(step));
      }
      sink.flush();
    }
    recordings.clear();  // no more callbacks into the sink
    sink.flush();
    // Per topic ("robot_state 200, task_targets 0"): an empty topic is seen in the exit line.
    // Read from the sink once its writers are gone, so that they add up to the total.
    std::string per_topic;
    for (size_t i = 0; i < topics.size(); ++i)
      per_topic += (i ? ", " : "") + topics[i] + " " + std::to_string(sink.count(topics[i]));
    const uint64_t n = sink.count();
    if (max_samples > 0 && n < max_samples && !shutdown_requested()) {
      log::error("only ", n, " of ", max_samples, " sample(s) within ", duration_s, " s (", per_topic, ")");
      rc = 1;
    } else {
      log::info("recorded ", n, " sample(s) (", per_topic, ")");
    }
  } catch (const std::exception& e) {
    log::error(e.what());
    rc = 1;
  }
  if (out != stdout) std::fclose(out);
  return rc;
}

}  // namespace hqp::tools

int main(int argc, char** argv) { return hqp::tools::run(argc, argv); }
