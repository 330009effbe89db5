// hqp-test-pub: publishes deterministic example samples (hqp_dds/samples.hpp) of the known
// message types, for tests and for trying hqp-topic. Usage: hqp-test-pub --help.
#include <chrono>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>

#include "cli_args.hpp"
#include "hqp_dds/log.hpp"
#include "hqp_dds/participant.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/registry.hpp"
#include "hqp_dds/shutdown.hpp"
#include "hqp_dds/wait.hpp"

namespace hqp {
namespace {

namespace fdds = eprosima::fastdds::dds;

const char* kUsage =
    "usage: hqp-test-pub [DDS options] [options]\n"
    "  --type T        RobotState | JointState | ConstraintBlock | JointVelocityCommand |\n"
    "                  SolverDiagnostics | TaskTarget | all (default RobotState)\n"
    "  --topic NAME    topic base name (default: the type's topic, see docs/dds.md); one type\n"
    "  --rate HZ       samples per second of each type (default 100)\n"
    "  --count N       stop after N samples of each type (default 0: until Ctrl-C)\n"
    "  --wait-matched N  wait for N readers on every topic before publishing (default 0)\n"
    "  --timeout S     for --wait-matched (default 10; exit 1 when it expires)\n"
    "  --deadline-ms D, --lease-ms L  stream QoS timing (default 20 and 50)\n"
    "Stream types use the stream QoS preset, TaskTarget the latched one.\n\n";

struct Output {
  const dds::KnownType* type;
  fdds::TypeSupport support;
  fdds::DataWriter* writer;
  void* data;
};

}  // namespace

int run(int argc, char** argv) {
  log::set_program("hqp-test-pub");
  install_shutdown_handlers();
  dds::DdsOptions opts;
  try {
    tools::CliArgs args(dds::parse_dds_flags(argc, argv, opts));
    if (args.flag("--help", "-h")) {
      std::cout << kUsage << dds::dds_flags_help();
      return 0;
    }
    const std::string type_name = args.value("--type").value_or("RobotState");
    const auto topic_override = args.value("--topic");
    const double rate = args.number("--rate", 100.0);
    const double count_value = args.number("--count", 0);
    const double wait_matched_value = args.number("--wait-matched", 0);
    const double timeout = args.number("--timeout", 10.0);
    const double deadline_ms = args.number("--deadline-ms", 20);
    const double lease_ms = args.number("--lease-ms", 50);
    if (!args.positionals().empty()) throw std::invalid_argument("unexpected argument " + args.positionals()[0]);
    // A negative --count ran until Ctrl-C, a negative --wait-matched wrapped around, a --rate
    // of 1e308 gave a 0 ns period.
    hqp::cli::require_in("--rate", rate, hqp::cli::above(0, 1e6), "Hz");
    hqp::cli::require_whole("--count", count_value, 0, 1e15);
    hqp::cli::require_whole("--wait-matched", wait_matched_value, 0, 1e6);
    hqp::cli::require_in("--timeout", timeout, hqp::cli::above(0, 1e9), "s");
    hqp::cli::require_in("--deadline-ms", deadline_ms, hqp::cli::above(0, 1e9), "ms");
    hqp::cli::require_in("--lease-ms", lease_ms, hqp::cli::above(0, 1e9), "ms");
    const long count = static_cast<long>(count_value);
    const size_t wait_matched = static_cast<size_t>(wait_matched_value);
    dds::StreamTiming timing;
    timing.deadline = std::chrono::microseconds(static_cast<long long>(1000 * deadline_ms));
    timing.liveliness_lease = std::chrono::microseconds(static_cast<long long>(1000 * lease_ms));

    std::vector<const dds::KnownType*> types;
    if (type_name == "all") {
      if (topic_override) throw std::invalid_argument("--topic needs a single --type");
      for (const auto& k : dds::known_types()) types.push_back(&k);
    } else if (const dds::KnownType* k = dds::find_known_type(type_name)) {
      types.push_back(k);
    } else {
      throw std::invalid_argument("unknown type " + type_name);
    }

    dds::Participant participant(opts, "hqp-test-pub");
    std::vector<Output> outputs;
    for (const dds::KnownType* k : types) {
      Output o{k, fdds::TypeSupport(k->make_type()), nullptr, nullptr};
      const std::string topic = participant.topic_name(topic_override.value_or(k->default_topic));
      fdds::Topic* t = participant.topic(topic, o.support);
      o.writer = participant.publisher()->create_datawriter(
          t, k->latched ? dds::latched_writer_qos() : dds::stream_writer_qos(timing));
      if (o.writer == nullptr) throw dds::DdsError("cannot create writer on " + topic);
      o.data = o.support->createData();
      log::info("writer ", topic, " type ", k->wire_name);
      outputs.push_back(o);
    }
    for (const Output& o : outputs) {
      if (wait_matched > 0 &&
          !dds::wait_for_matched(o.writer, wait_matched,
                                 std::chrono::milliseconds(static_cast<long long>(timeout * 1000)))) {
        log::error("no ", wait_matched, " reader(s) matched on ", o.writer->get_topic()->get_name(),
                   " within ", timeout, " s");
        return 1;
      }
    }

    const auto period = std::chrono::nanoseconds(static_cast<long long>(1e9 / rate));
    auto next = std::chrono::steady_clock::now();
    uint64_t seq = 0;
    while (!shutdown_requested() && (count <= 0 || seq < static_cast<uint64_t>(count))) {
      ++seq;
      for (Output& o : outputs) {
        o.type->fill_example(o.data, seq);
        o.writer->write(o.data);
      }
      next += period;
      std::this_thread::sleep_until(next);  // the publishing clock, not a synchronisation
    }
    log::info("published ", seq, " sample(s) of ", outputs.size(), " type(s)");
    for (Output& o : outputs) o.support->deleteData(o.data);
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "hqp-test-pub: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    log::error(e.what());
    return 1;
  }
}

}  // namespace hqp

int main(int argc, char** argv) { return hqp::run(argc, argv); }
