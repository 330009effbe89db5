// hqp-loop-bench: measures a running control graph from outside (launch_scripts/bench_loop.sh
// starts the graph). Subscribes to robot_state, joint_velocity_command, solver_diagnostics and
// constraint_blocks for --duration seconds and prints, from the stamps and the diagnostics:
//   end-to-end latency: command reception (here) - state stamp (robot_state, at publication),
//                       matched by the command's state_seq;
//   solver cycle:       diagnostics cycle_time (state taken -> command published) and solve_time;
//   transport:          end-to-end - solver cycle (state to the solver, command to here, wake-ups);
//   collision:          block reception (here) - block stamp (the state's), i.e. state transport +
//                       distance computation + block transport (parallel to the solver in latest mode);
//   missed cycles:      states never answered by a command, state periods > 1.5 nominal periods,
//                       and state sequence gaps seen here; the misses grouped into events (runs
//                       less than 10 periods apart: one stall each, miss_events.hpp);
//   machine stalls:     with --probe-priority, one timer-probe thread per CPU (timer_probe.hpp)
//                       at a SCHED_FIFO priority above the whole graph runs during the window,
//                       woken every --probe-period-us P (default T); an event during which a
//                       probe woke more than P / 4 late is counted as the machine's (the thread
//                       above everything was not run). A stall of 1.25 P or more covers one of
//                       its deadlines by P / 4 at least, so it is always seen; a shorter one
//                       (a cycle can be missed from a delay of T / 2 on) when it covers one.
//                       Each wake-up costs the graph a little: measured at 1 kHz, P = T left
//                       the figures as without a probe, P = T / 2 raised the end-to-end median
//                       by 15 %, P = T / 4 doubled the collision block's median.
// Same host only (one system clock). Usage: hqp-loop-bench --help.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "hqp_cli/quantile.hpp"
#include "machine_probe.hpp"
#include "miss_events.hpp"
#include "node_command_line.hpp"
#include "hqp_dds/endpoints.hpp"
#include "hqp_dds/log.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/realtime.hpp"
#include "hqp_dds/shutdown.hpp"
#include "hqp_dds/topics.hpp"

namespace hqp::tools {
namespace {

namespace fdds = eprosima::fastdds::dds;

const char* kUsage =
    "usage: hqp-loop-bench [DDS options] [--duration S] [--rate HZ] [--wait S] [--probe-priority N]\n"
    "                      [--probe-period-us P] [--rt-priority N] [--mlockall]\n"
    "  --duration S          measurement window (default 60)\n"
    "  --rate HZ             nominal state rate, for the missed-period count (default 1000)\n"
    "  --wait S              how long to wait for the graph's first 100 tracking commands, after\n"
    "                        which the window opens (default 20)\n"
    "  --probe-priority N    during the window, one timer-probe thread per CPU at SCHED_FIFO N (give\n"
    "                        it a priority above every process of the graph), woken every P us; a\n"
    "                        missed-cycle event during which a probe woke more than P/4 late is the\n"
    "                        machine's (default 0: no probe)\n"
    "  --probe-period-us P   the probe's period (default: the nominal period); every stall of\n"
    "                        1.25 P or more is seen, shorter ones when they cover a deadline\n"
    "Prints latency figures of the running graph (see the header of hqp_loop_bench.cpp).\n"
    "Exit 0, 1 if 100 tracking commands did not arrive within --wait, 2 on bad arguments.\n\n";

double stampOf(const std_msgs::msg::Header& h) { return h.stamp().sec() + 1e-9 * h.stamp().nanosec(); }

struct Rec {
  std::uint64_t seq;
  double stamp, rx, a, b;  // a, b: message-specific (diagnostics: cycle, solve time)
};

template <class Msg>
class Recorder : public fdds::DataReaderListener {
 public:
  // count() counts the samples for which `counts` holds (all of them without it).
  explicit Recorder(bool (*fill)(const Msg&, Rec&), bool (*counts)(const Rec&) = nullptr)
      : fill_(fill), counts_(counts) {
    recs_.reserve(200000);
  }
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&msg_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      Rec r{0, 0, systemNow(), 0, 0};
      if (!fill_(msg_, r)) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      if (on_) recs_.push_back(r);
      if (!counts_ || counts_(r)) ++count_;
    }
  }
  void start() {
    std::lock_guard<std::mutex> lock(mutex_);
    on_ = true;
  }
  std::vector<Rec> stop() {
    std::lock_guard<std::mutex> lock(mutex_);
    on_ = false;
    return recs_;
  }
  std::uint64_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }

 private:
  bool (*fill_)(const Msg&, Rec&);
  bool (*counts_)(const Rec&);
  Msg msg_;
  std::mutex mutex_;
  bool on_ = false;
  std::uint64_t count_ = 0;
  std::vector<Rec> recs_;
};

void row(const char* name, const cli::Summary& s) {
  std::printf("  %-34s %9.1f %9.1f %9.1f %9zu\n", name, s.median * 1e6, s.p99 * 1e6, s.max * 1e6, s.n);
}

/// One line for the events, then the largest ones (kListedMissEvents), in time order: a period in
/// their times points at its cause (a timer of the machine, of a process, of the scenario). With
/// the machine probe's stalls (relative times, as the events'), each event says whether the
/// machine stalled meanwhile, and the misses outside such events are counted.
void printMissEvents(const std::vector<MissEvent>& events, double T, const std::vector<Stall>* stalls,
                     double probe_period) {
  if (events.empty()) return;
  size_t with_late = 0, machine_events = 0, machine_misses = 0, misses = 0;
  const double margin = 0.5 * kMissEventGap * T;
  auto machines = [&](const MissEvent& e) { return stallAccountsFor(e, stallsNear(e, *stalls, margin), T, probe_period); };
  for (const MissEvent& e : events) {
    with_late += e.longest_period > 0;
    misses += e.misses;
    if (stalls && machines(e)) {
      ++machine_events;
      machine_misses += e.misses;
    }
  }
  std::printf("  missed cycles in %zu event(s) (misses < %.0f periods apart); %zu with a late state period: "
              "robot_state, the graph's highest priority, was late itself\n",
              events.size(), kMissEventGap, with_late);
  if (stalls)
    std::printf("  %zu of the %zu event(s) (%zu of %zu misses) during a stall of the machine probe as long as "
                "robot_state's lateness (a thread above the whole graph not run: the machine's); missed cycles "
                "outside them: %zu\n",
                machine_events, events.size(), machine_misses, misses, misses - machine_misses);
  for (const MissEvent& e : largestEvents(events, kListedMissEvents)) {
    std::printf("    at %7.3f s: %zu miss(es) over %.1f ms", e.start, e.misses, (e.end - e.start) * 1e3);
    if (e.longest_period > 0)
      std::printf(", state period up to %.2f ms (%.1f T)", e.longest_period * 1e3, e.longest_period / T);
    if (stalls) {
      const StallMatch m = stallsNear(e, *stalls, margin);
      if (m.stalls > 0)
        std::printf("; machine probe stalled %.2f ms (CPU %s)%s", m.longest * 1e3, cpuList(m.cpu_mask).c_str(),
                    stallAccountsFor(e, m, T, probe_period) ? "" : ", too short for it");
      else
        std::printf("; machine probe on time");
    }
    std::printf("\n");
  }
}

}  // namespace

int run(int argc, char** argv) {
  log::set_program("hqp-loop-bench");
  install_shutdown_handlers();
  dds::DdsOptions opts;
  double duration_s = 60, rate = 1000, wait_s = 20, probe_priority = 0, probe_period_us = 0;
  dds::RealtimeOptions realtime;
  const int rc = parse_node_command_line("hqp-loop-bench", argc, argv, kUsage, opts, realtime, [&](CliArgs& args) {
    duration_s = args.number("--duration", 60);
    rate = args.number("--rate", 1000);
    wait_s = args.number("--wait", 20);
    probe_priority = args.number("--probe-priority", 0);
    probe_period_us = args.number("--probe-period-us", 1e6 / rate);
    if (!args.positionals().empty()) throw std::invalid_argument("unexpected argument " + args.positionals()[0]);
    hqp::cli::require_in("--duration", duration_s, hqp::cli::above(0, 1e9), "s");
    hqp::cli::require_in("--rate", rate, hqp::cli::above(0, 1e6), "Hz");
    hqp::cli::require_in("--wait", wait_s, hqp::cli::within(0, 1e9), "s");
    hqp::cli::require_whole("--probe-priority", probe_priority, 0, 99);  // 0: no probe
    hqp::cli::require_in("--probe-period-us", probe_period_us, hqp::cli::within(50, 1e6), "us");
  });
  if (rc >= 0) return rc;
  try {
    dds::apply_realtime(realtime);  // before the participant: its threads inherit it
    dds::Participant p(opts, "hqp-loop-bench");
    Recorder<msg::RobotState> states(+[](const msg::RobotState& m, Rec& r) {
      r.seq = m.seq();
      r.stamp = stampOf(m.header());
      return true;
    });
    // The window opens after 100 tracking commands (mode 0): the solver holds at start-up until
    // every required block has arrived (collision's first one ~0.4 s after the first command
    // here), and that start-up, with its first solve of the collision rows, is not the loop's
    // steady state (it was counted in the window before: ~350 holds and one unanswered state).
    Recorder<msg::JointVelocityCommand> commands(
        +[](const msg::JointVelocityCommand& m, Rec& r) {
          r.seq = m.state_seq();
          r.stamp = stampOf(m.header());
          r.a = m.mode();
          return true;
        },
        +[](const Rec& r) { return r.a == 0; });
    Recorder<msg::SolverDiagnostics> diags(+[](const msg::SolverDiagnostics& m, Rec& r) {
      r.seq = m.state_seq();
      r.a = m.cycle_time();
      r.b = m.solve_time();
      return true;
    });
    Recorder<msg::ConstraintBlock> blocks(+[](const msg::ConstraintBlock& m, Rec& r) {
      r.seq = m.state_seq();
      r.stamp = stampOf(m.header());
      r.a = m.rows();
      return true;
    });
    // Deeper than the graph's keep-last 1: the stream writers are best effort, keep-last 1, and a
    // listener of this process that runs late (e.g. behind the machine probe's threads) would
    // otherwise have a command overwritten by the next one before taking it, and count its state
    // as unanswered: a miss of the bench, not of the graph. The depth is the reader's alone (no
    // QoS match changes).
    auto untimed = dds::stream_reader_qos(dds::kUntimed);
    untimed.history().depth = 64;
    dds::Reader<msg::RobotState> rs(p, p.topic_name(dds::topics::robot_state), untimed, &states);
    dds::Reader<msg::JointVelocityCommand> rc(p, p.topic_name(dds::topics::joint_velocity_command), untimed, &commands);
    dds::Reader<msg::SolverDiagnostics> rd(p, p.topic_name(dds::topics::solver_diagnostics), untimed, &diags);
    dds::Reader<msg::ConstraintBlock> rb(p, p.topic_name(dds::topics::constraint_blocks), untimed, &blocks);

    using namespace std::chrono;
    const auto give_up = steady_clock::now() + duration_cast<steady_clock::duration>(duration<double>(wait_s));
    while (commands.count() < 100 && steady_clock::now() < give_up && !shutdown_requested())
      wait_for_shutdown(milliseconds(20));
    if (commands.count() < 100) {
      log::error("no 100 tracking commands (mode 0) from the graph within ", wait_s, " s (domain ", opts.domain_id, ", topic ",
                 p.topic_name(dds::topics::joint_velocity_command), ")");
      return 1;
    }
    std::fprintf(stderr, "hqp-loop-bench: measuring for %.0f s\n", duration_s);
    std::unique_ptr<MachineProbe> probe;
    if (probe_priority > 0) {
      probe = std::make_unique<MachineProbe>(static_cast<int>(probe_priority), probe_period_us * 1e-6, duration_s);
      probe->start();
    }
    states.start();
    commands.start();
    diags.start();
    blocks.start();
    wait_for_shutdown(duration_cast<milliseconds>(duration<double>(duration_s)));
    const auto S = states.stop();
    const auto C = commands.stop();
    const auto D = diags.stop();
    const auto B = blocks.stop();
    if (probe) probe->stop();

    std::unordered_map<std::uint64_t, const Rec*> state_of, diag_of;
    for (const Rec& r : S) state_of[r.seq] = &r;
    for (const Rec& r : D) diag_of[r.seq] = &r;
    std::unordered_map<std::uint64_t, double> cmd_rx;
    size_t holds = 0;
    for (const Rec& r : C) {
      cmd_rx.emplace(r.seq, r.rx);
      holds += r.a != 0;
    }
    std::vector<double> e2e, cycle, solve, transport, coll, period, state_rx;
    for (const Rec& r : C) {
      auto it = state_of.find(r.seq);
      if (it == state_of.end()) continue;
      if (cmd_rx[r.seq] != r.rx) continue;  // first answer only
      const double l = r.rx - it->second->stamp;
      e2e.push_back(l);
      auto d = diag_of.find(r.seq);
      if (d != diag_of.end()) transport.push_back(l - d->second->a);
    }
    for (const Rec& r : D) {
      cycle.push_back(r.a);
      solve.push_back(r.b);
    }
    for (const Rec& r : B) coll.push_back(r.rx - r.stamp);
    size_t late = 0, gaps = 0, unanswered = 0, unanswered_with_diag = 0;
    const double T = 1.0 / rate;
    std::vector<Miss> misses;
    for (size_t i = 1; i < S.size(); ++i) {
      const double dt = S[i].stamp - S[i - 1].stamp;
      period.push_back(dt);
      if (dt > 1.5 * T) {
        ++late;
        misses.push_back({S[i].stamp - S.front().stamp, dt});
      }
      if (S[i].seq != S[i - 1].seq + 1) gaps += S[i].seq - S[i - 1].seq - 1;
    }
    for (const Rec& r : S) {
      state_rx.push_back(r.rx - r.stamp);
      // The last states of the window may be answered after it closed.
      if (r.stamp < S.back().stamp - 0.05 && cmd_rx.find(r.seq) == cmd_rx.end()) {
        ++unanswered;
        // The solver's diagnostics name the state: it was solved, its command did not arrive here.
        unanswered_with_diag += diag_of.count(r.seq);
        misses.push_back({r.stamp - S.front().stamp, 0.0});
      }
    }

    const cli::Summary se2e = cli::summarize(e2e), scyc = cli::summarize(cycle), ssol = cli::summarize(solve),
                       str = cli::summarize(transport), scoll = cli::summarize(coll);
    std::printf("hqp-loop-bench: %s, %.0f s at %.0f Hz (nominal)\n", p.topic_name("").c_str(), duration_s, rate);
    std::printf("  %-34s %9s %9s %9s %9s\n", "[us]", "median", "p99", "max", "samples");
    row("end-to-end state -> command", se2e);
    row("  solver cycle (diagnostics)", scyc);
    row("    of which HQP solve", ssol);
    row("  transport + wake-ups (e2e - cycle)", str);
    row("state -> this reader", cli::summarize(state_rx));
    row("collision block (state -> block here)", scoll);
    row("state period", cli::summarize(period));
    std::printf("  share of the median end-to-end: solver %.0f%% (HQP solve %.0f%%), transport %.0f%%; collision "
                "runs beside it (its median is %.0f%% of the period)\n",
                100 * scyc.median / se2e.median, 100 * ssol.median / se2e.median, 100 * str.median / se2e.median,
                100 * scoll.median / T);
    std::printf("  states %zu, commands %zu (hold %zu), unanswered states %zu (%zu of them solved: diagnostics, but "
                "no command, arrived), late periods (> 1.5 T) %zu, state seq gaps here %zu\n",
                S.size(), C.size(), holds, unanswered, unanswered_with_diag, late, gaps);
    std::printf("  target p99 < 1000 us: %s; missed cycles (unanswered + late): %zu\n",
                se2e.p99 < 1e-3 ? "met" : "NOT met", unanswered + late);
    std::vector<Stall> stalls;
    if (probe) {
      probe->printSummary();
      stalls = probe->stalls();
      const double t0 = S.empty() ? 0.0 : S.front().stamp;
      for (Stall& s : stalls) {  // onto the events' clock
        s.begin -= t0;
        s.end -= t0;
      }
    }
    printMissEvents(groupMisses(misses, kMissEventGap * T), T, probe ? &stalls : nullptr, probe_period_us * 1e-6);
    return 0;
  } catch (const std::exception& e) {
    log::error(e.what());
    return 1;
  }
}

}  // namespace hqp::tools

int main(int argc, char** argv) { return hqp::tools::run(argc, argv); }
