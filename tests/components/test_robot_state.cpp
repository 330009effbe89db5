// robot_state as a real process: it integrates a constant command exactly (closed form), brings
// the robot to rest when commands stop and resumes when they come back, and refuses commands
// that do not fit the model with one logged reason each.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "child_process.hpp"
#include "component_support.hpp"
#include "hqp/geometry/model.hpp"
#include "hqp_dds/endpoints.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/topics.hpp"
#include "state_layout.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using hqp::msg::JointVelocityCommand;
using hqp::msg::RobotState;
using States = std::vector<RobotState>;

const std::string kRobots = HQP_GEOMETRY_ROBOTS_DIR;
const std::string kTalos = kRobots + "/talos/talos_reduced.urdf";
const std::string kPanda = kRobots + "/panda/panda.urdf";

std::chrono::milliseconds tolerance() {
  const char* v = std::getenv("HQP_TEST_TIMING_TOLERANCE_MS");
  return std::chrono::milliseconds(v != nullptr ? std::atoi(v) : 60);
}

// Publishes one command at 200 Hz from its own thread (the publishing clock, not a
// synchronisation) until stopped; remembers when it last wrote.
class CommandStream {
 public:
  CommandStream(hqp::dds::Writer<JointVelocityCommand>& w, JointVelocityCommand cmd) : writer_(w), cmd_(std::move(cmd)) {
    thread_ = std::thread([this] {
      auto next = Clock::now();
      uint64_t seq = 0;
      while (!stop_) {
        cmd_.seq(++seq);
        writer_.write(cmd_);
        last_write_ns_ = Clock::now().time_since_epoch().count();
        next += 5ms;
        std::this_thread::sleep_until(next);
      }
    });
  }
  ~CommandStream() { stop(); }
  // Stops and returns the time of the last write.
  Clock::time_point stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return Clock::time_point(Clock::duration(last_write_ns_.load()));
  }

 private:
  hqp::dds::Writer<JointVelocityCommand>& writer_;
  JointVelocityCommand cmd_;
  std::atomic<bool> stop_{false};
  std::atomic<Clock::rep> last_write_ns_{0};
  std::thread thread_;
};

bool velocity_is(const RobotState& s, const JointVelocityCommand& c) {
  if (s.velocity() != c.velocity()) return false;
  if (!s.has_free_flyer()) return true;
  const auto& a = s.base_twist();
  const auto& b = c.base_twist();
  return a.linear().x() == b.linear().x() && a.linear().y() == b.linear().y() &&
         a.linear().z() == b.linear().z() && a.angular().x() == b.angular().x() &&
         a.angular().y() == b.angular().y() && a.angular().z() == b.angular().z();
}

bool at_rest(const RobotState& s) {
  for (double v : s.velocity()) {
    if (v != 0.0) return false;
  }
  if (s.has_free_flyer()) {
    const auto& t = s.base_twist();
    return t.linear().x() == 0 && t.linear().y() == 0 && t.linear().z() == 0 && t.angular().x() == 0 &&
           t.angular().y() == 0 && t.angular().z() == 0;
  }
  return true;
}

JointVelocityCommand track_command(size_t joints, double scale) {
  JointVelocityCommand c;
  c.mode(hqp::msg::kTrack);
  c.velocity().resize(joints);
  for (size_t i = 0; i < joints; ++i) c.velocity()[i] = scale * std::sin(1.0 + static_cast<double>(i));
  return c;
}

// One test's graph: robot_state (stderr in a log file), the test's command writer and state reader.
struct Fixture {
  Fixture(int domain, const std::string& urdf, bool free_flyer, std::vector<std::string> extra)
      : opts(hqp::dds::options_from_env()), dir(hqp::test::make_temp_dir("robot_state_test")),
        log(dir + "/robot_state.log") {
    opts.domain_id = domain;
    opts.ns = hqp::test::unique_namespace("robot_state_test");
    std::vector<std::string> argv{HQP_ROBOT_STATE_EXE, "--domain", std::to_string(domain), "--namespace",
                                  opts.ns, "--urdf", urdf, free_flyer ? "--free-flyer" : "--fixed-base"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    child = std::make_unique<hqp::test::ChildProcess>(hqp::test::with_log(argv, log));
    participant = std::make_unique<hqp::dds::Participant>(opts, "robot_state_test");
    commands = std::make_unique<hqp::dds::Writer<JointVelocityCommand>>(
        *participant, participant->topic_name(hqp::dds::topics::joint_velocity_command),
        hqp::dds::stream_writer_qos());
    states = std::make_unique<hqp::dds::Reader<RobotState>>(
        *participant, participant->topic_name(hqp::dds::topics::robot_state),
        hqp::dds::stream_reader_qos(hqp::dds::kUntimed), &collector);
  }
  ~Fixture() {
    states.reset();
    commands.reset();
    participant.reset();
    child.reset();  // SIGTERM, then reaped
    hqp::test::clean_shm();
  }
  void connect() {
    ASSERT_TRUE(states->wait_for_matched(1, 10s)) << "no robot_state writer; log:\n" << hqp::test::read_text(log);
    ASSERT_TRUE(commands->wait_for_matched(1, 10s)) << "robot_state reads no command";
    ASSERT_TRUE(collector.wait([](const States& s) { return !s.empty(); }, 10s)) << "no state";
  }
  // Stops robot_state with SIGINT and checks its clean exit and final report.
  void stop_cleanly() {
    child->signal(SIGINT);
    const auto status = child->wait(10s);
    ASSERT_TRUE(status.has_value());
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << hqp::test::read_text(log);
    EXPECT_EQ(hqp::test::count_lines_with(log, "missed cycle(s)"), 1) << hqp::test::read_text(log);
  }

  hqp::dds::DdsOptions opts;
  std::string dir, log;
  hqp::test::Collector<RobotState> collector;  // outlives the reader
  std::unique_ptr<hqp::test::ChildProcess> child;
  std::unique_ptr<hqp::dds::Participant> participant;
  std::unique_ptr<hqp::dds::Writer<JointVelocityCommand>> commands;
  std::unique_ptr<hqp::dds::Reader<RobotState>> states;
};

TEST(RobotState, IntegratesConstantCommandAsClosedForm) {
  const auto model = hqp::geometry::loadModel(kTalos, {true});
  const hqp::components::StateLayout layout(model);
  const double rate = 1000.0, dt = 1.0 / rate;
  // A long command timeout: a scheduling hiccup of the test must not put the robot at rest.
  Fixture f(84, kTalos, true, {"--rate", "1000", "--command-timeout-ms", "500"});
  f.connect();

  JointVelocityCommand cmd = track_command(layout.joint_names().size(), 0.2);
  cmd.has_free_flyer(true);
  cmd.base_twist().linear().x(0.05); cmd.base_twist().linear().y(-0.02); cmd.base_twist().linear().z(0.01);
  cmd.base_twist().angular().x(0.02); cmd.base_twist().angular().y(0.03); cmd.base_twist().angular().z(-0.1);
  CommandStream stream(*f.commands, cmd);

  const int n_cycles = 300;
  uint64_t a_seq = 0;
  ASSERT_TRUE(f.collector.wait([&](const States& s) {
    for (const auto& st : s) {
      if (a_seq == 0 && velocity_is(st, cmd)) a_seq = st.seq();
      if (a_seq != 0 && st.seq() >= a_seq + n_cycles && velocity_is(st, cmd)) return true;
    }
    return false;
  }, 10s)) << "robot_state does not track the command";
  stream.stop();

  const States all = f.collector.samples();
  const RobotState* a = nullptr;
  const RobotState* b = nullptr;
  for (const auto& st : all) {
    if (st.seq() == a_seq) a = &st;
    if (a != nullptr && b == nullptr && st.seq() > a_seq) {
      EXPECT_TRUE(velocity_is(st, cmd)) << "a state between the two compared has another velocity: seq " << st.seq();
    }
    if (a != nullptr && b == nullptr && st.seq() >= a_seq + n_cycles) b = &st;
  }
  ASSERT_TRUE(a != nullptr && b != nullptr);
  EXPECT_EQ(hqp::test::count_lines_with(f.log, "brought to rest"), 0) << hqp::test::read_text(f.log);

  Eigen::VectorXd qa, va, qb, vb;
  std::string why;
  ASSERT_TRUE(layout.from_message(*a, qa, va, &why)) << why;
  ASSERT_TRUE(layout.from_message(*b, qb, vb, &why)) << why;
  // Constant v over n cycles: joints q_a + n dt v; the base X_a exp(n dt [v]) (one exponential
  // of the whole interval is the closed form of the n small ones).
  const double t = static_cast<double>(b->seq() - a->seq()) * dt;
  Eigen::VectorXd expected(model.nq);
  hqp::geometry::integrate(model, qa, va, t, expected);
  for (int i = 7; i < model.nq; ++i) EXPECT_NEAR(qb[i], expected[i], 1e-9) << "q[" << i << "]";
  EXPECT_LT((qb.head<3>() - expected.head<3>()).norm(), 1e-9);
  const double dot = std::abs(qb.segment<4>(3).dot(expected.segment<4>(3)));
  EXPECT_NEAR(dot, 1.0, 1e-12);
  // The base did move (the check above is not trivially true).
  EXPECT_GT((qb.head<3>() - qa.head<3>()).norm(), 1e-3);
  f.stop_cleanly();
}

TEST(RobotState, RestsWhenCommandsStopAndResumes) {
  const auto model = hqp::geometry::loadModel(kPanda, {false});
  const hqp::components::StateLayout layout(model);
  const auto timeout = 50ms;
  Fixture f(85, kPanda, false, {"--command-timeout-ms", "50"});
  f.connect();
  const JointVelocityCommand cmd = track_command(layout.joint_names().size(), 0.1);
  auto tracking_after = [&](size_t from) {
    return [&, from](const States& s) {
      for (size_t i = from; i < s.size(); ++i) {
        if (velocity_is(s[i], cmd)) return true;
      }
      return false;
    };
  };

  auto stream = std::make_unique<CommandStream>(*f.commands, cmd);
  ASSERT_TRUE(f.collector.wait(tracking_after(0), 10s)) << hqp::test::read_text(f.log);
  const Clock::time_point last_write = stream->stop();
  const size_t from = f.collector.size();
  size_t rest_index = 0;
  ASSERT_TRUE(f.collector.wait([&](const States& s) {
    for (size_t i = from; i < s.size(); ++i) {
      if (at_rest(s[i])) { rest_index = i; return true; }
    }
    return false;
  }, 5s)) << "robot not brought to rest";
  const auto rest_at = f.collector.arrivals()[rest_index];
  const auto delay = std::chrono::duration_cast<std::chrono::microseconds>(rest_at - last_write);
  std::printf("at rest %.1f ms after the last command (timeout %lld ms)\n", delay.count() / 1000.0,
              static_cast<long long>(timeout.count()));
  EXPECT_GE(delay, timeout - 1ms);
  EXPECT_LE(delay, timeout + tolerance());
  EXPECT_GE(hqp::test::count_lines_with(f.log, "brought to rest"), 1);

  // Commands come back: the robot tracks again and says so once.
  const size_t before_resume = f.collector.size();
  stream = std::make_unique<CommandStream>(*f.commands, cmd);
  ASSERT_TRUE(f.collector.wait(tracking_after(before_resume), 10s)) << "no resume";
  EXPECT_GE(hqp::test::count_lines_with(f.log, "commands resumed"), 1) << hqp::test::read_text(f.log);

  // Tracking, then hold commands: zero velocity while commands keep coming (the states are
  // checked on arrival; the log line is re-read with each state, no sleep).
  stream->stop();
  JointVelocityCommand hold;
  hold.mode(hqp::msg::kHold);
  const size_t before_hold = f.collector.size();
  stream = std::make_unique<CommandStream>(*f.commands, hold);
  ASSERT_TRUE(f.collector.wait([&](const States& s) {
    return s.size() > before_hold && at_rest(s.back()) &&
           hqp::test::count_lines_with(f.log, "hold command") > 0;
  }, 10s)) << hqp::test::read_text(f.log);
  stream->stop();
  f.stop_cleanly();
}

// Publishes `cmd` at 200 Hz until the log holds `text` (a check per publication, no sleep
// as synchronisation); false after the timeout.
bool publish_until_logged(Fixture& f, JointVelocityCommand cmd, const std::string& text,
                          std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  auto next = Clock::now();
  uint64_t seq = 1000;
  while (Clock::now() < end) {
    cmd.seq(++seq);
    f.commands->write(cmd);
    if (hqp::test::count_lines_with(f.log, text) > 0) return true;
    next += 5ms;
    std::this_thread::sleep_until(next);  // the publishing clock
  }
  return false;
}

TEST(RobotState, RefusesBadCommandsWithOneLoggedReasonEach) {
  const auto model = hqp::geometry::loadModel(kPanda, {false});
  const hqp::components::StateLayout layout(model);
  const size_t n = layout.joint_names().size();
  Fixture f(86, kPanda, false, {});
  f.connect();

  JointVelocityCommand too_short = track_command(3, 0.1);
  const std::string reason_size = "command has 3 joint velocities, the model has " + std::to_string(n) + " joints";
  ASSERT_TRUE(publish_until_logged(f, too_short, reason_size, 10s)) << hqp::test::read_text(f.log);

  JointVelocityCommand bad_names = track_command(n, 0.1);
  bad_names.name(layout.joint_names());
  bad_names.name()[1] = "no_such_joint";
  const std::string reason_name = "command joint 1 is 'no_such_joint'";
  ASSERT_TRUE(publish_until_logged(f, bad_names, reason_name, 10s)) << hqp::test::read_text(f.log);

  JointVelocityCommand with_base = track_command(n, 0.1);
  with_base.has_free_flyer(true);
  ASSERT_TRUE(publish_until_logged(f, with_base, "command has a base twist, the model has no free flyer", 10s));

  // The same faults again, then a good command (named, in state order) that moves the robot.
  for (int i = 0; i < 20; ++i) {
    f.commands->write(too_short);
    f.commands->write(bad_names);
  }
  const size_t before_good = f.collector.size();
  JointVelocityCommand good = track_command(n, 0.1);
  good.name(layout.joint_names());
  CommandStream stream(*f.commands, good);
  ASSERT_TRUE(f.collector.wait([&](const States& s) {
    return s.size() > before_good && velocity_is(s.back(), good);
  }, 10s)) << hqp::test::read_text(f.log);
  stream.stop();

  // No refused command moved the robot: every state before the good command is at rest.
  const States all = f.collector.samples();
  for (size_t i = 0; i < before_good; ++i) EXPECT_TRUE(at_rest(all[i])) << "state seq " << all[i].seq();
  EXPECT_EQ(hqp::test::count_lines_with(f.log, reason_size), 1) << hqp::test::read_text(f.log);
  EXPECT_EQ(hqp::test::count_lines_with(f.log, reason_name), 1) << hqp::test::read_text(f.log);
  f.stop_cleanly();
}

// The newest received state's seq (0 before any), read under the collector's lock.
uint64_t latest_seq(hqp::test::Collector<RobotState>& c) {
  uint64_t seq = 0;
  c.wait([&](const States& s) {
    seq = s.empty() ? 0 : s.back().seq();
    return true;
  }, 0ms);
  return seq;
}

// A command is applied only while the state it answers is young enough (--command-max-age-ms,
// counted from that state, not from the command's arrival), and never when it answers a state
// this robot_state has not published (another run's). The commands here arrive at 200 Hz, so
// none is refused by the timeout.
TEST(RobotState, RefusesCommandsAnsweringTooOldAState) {
  const auto model = hqp::geometry::loadModel(kPanda, {false});
  const hqp::components::StateLayout layout(model);
  // 200 states at 1 kHz: the fresh commands below answer a state a few ms old, with room for a
  // loaded machine; the stale ones answer state 1, more than 600 states old.
  Fixture f(94, kPanda, false, {"--rate", "1000", "--command-max-age-ms", "200", "--command-timeout-ms", "500"});
  f.connect();
  ASSERT_TRUE(f.collector.wait([](const States& s) { return !s.empty() && s.back().seq() > 600; }, 10s));
  JointVelocityCommand cmd = track_command(layout.joint_names().size(), 0.1);

  // Answering state 1, arriving every 5 ms: not applied, said once.
  const size_t before_stale = f.collector.size();
  cmd.state_seq(1);
  const std::string stale_line = "states old, beyond the command age limit of 200 ms";
  ASSERT_TRUE(publish_until_logged(f, cmd, stale_line, 10s)) << hqp::test::read_text(f.log);
  const uint64_t stale_logged_at = latest_seq(f.collector);
  // Keep sending it while 200 more states come.
  {
    uint64_t seq = 3000;
    auto next = Clock::now();
    const auto end = next + 10s;
    while (latest_seq(f.collector) < stale_logged_at + 200 && Clock::now() < end) {
      cmd.seq(++seq);
      f.commands->write(cmd);
      next += 5ms;
      std::this_thread::sleep_until(next);  // the publishing clock
    }
  }
  const uint64_t stale_until = latest_seq(f.collector);
  ASSERT_GE(stale_until, stale_logged_at + 200);
  EXPECT_TRUE(f.collector.wait([&](const States& s) {
    for (size_t i = before_stale; i < s.size(); ++i) {
      if (!at_rest(s[i])) return false;
    }
    return true;
  }, 0ms)) << "a command answering a state beyond the age limit moved the robot";
  EXPECT_EQ(hqp::test::count_lines_with(f.log, stale_line), 1) << hqp::test::read_text(f.log);

  // Answering the newest state the test has: applied, and said so.
  {
    uint64_t seq = 5000;
    auto next = Clock::now();
    const auto end = next + 10s;
    bool moved = false;
    while (!moved && Clock::now() < end) {
      cmd.seq(++seq);
      cmd.state_seq(latest_seq(f.collector));
      f.commands->write(cmd);
      moved = f.collector.wait([&](const States& s) { return s.back().seq() > stale_until && velocity_is(s.back(), cmd); }, 0ms);
      next += 5ms;
      std::this_thread::sleep_until(next);
    }
    ASSERT_TRUE(moved) << hqp::test::read_text(f.log);
  }
  EXPECT_EQ(hqp::test::count_lines_with(f.log, "commands resumed"), 1) << hqp::test::read_text(f.log);

  // Answering a state far ahead of this run's (a previous run's command): not applied.
  cmd.state_seq(latest_seq(f.collector) + 1000000);
  ASSERT_TRUE(publish_until_logged(f, cmd, "which this robot_state has not published", 10s))
      << hqp::test::read_text(f.log);
  ASSERT_TRUE(f.collector.wait([&](const States& s) { return at_rest(s.back()); }, 5s));
  f.stop_cleanly();
  EXPECT_EQ(hqp::test::count_lines_with(f.log, ", 2 stale-command event(s)"), 1) << hqp::test::read_text(f.log);
}

TEST(RobotState, BadArgumentsExitNonZero) {
  hqp::test::ChildProcess no_urdf({HQP_ROBOT_STATE_EXE, "--rate", "1000"});
  auto status = no_urdf.wait(10s);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 2);
  // robot_state with `args` exits 2 before any participant, its log naming `text` once.
  const std::string dir = hqp::test::make_temp_dir("robot_state_args");
  int runs = 0;
  auto expect_refused = [&](const std::vector<std::string>& args, const std::string& text) {
    std::vector<std::string> argv{HQP_ROBOT_STATE_EXE, "--urdf", kPanda};
    argv.insert(argv.end(), args.begin(), args.end());
    const std::string log = dir + "/log" + std::to_string(++runs);
    hqp::test::ChildProcess p(hqp::test::with_log(argv, log));
    const auto st = p.wait(10s);
    ASSERT_TRUE(st.has_value()) << text;
    EXPECT_TRUE(WIFEXITED(*st) && WEXITSTATUS(*st) == 2) << hqp::test::read_text(log);
    EXPECT_EQ(hqp::test::count_lines_with(log, text), 1) << hqp::test::read_text(log);
  };
  // An age limit below one period would refuse every command (each answers a state at least
  // one period old).
  expect_refused({"--command-max-age-ms", "0.5"}, "--command-max-age-ms must be at least one period");
  // A rate whose period rounds to 0 ns (found by fuzzing the config: rate_hz 1e308 stopped the
  // loop with "loop period must be > 0", exit 1, the key unnamed).
  expect_refused({"--rate", "1e308"}, "--rate (rate_hz) must be in (0, 100000] Hz, got 1e308");
  // A decimation read as an int: 2.5 became 2 (the flag) and 1e30 was undefined (the file).
  expect_refused({"--joint-states-decimation", "2.5"}, "--joint-states-decimation: expected an integer, got '2.5'");
  const std::string config = dir + "/decimation.json";
  std::ofstream(config) << R"({"joint_states_decimation": 1e30})";
  expect_refused({"--config", config}, "decimation.json: joint_states_decimation must be a whole number in [0, 1e9], got 1e30");
  hqp::test::ChildProcess missing({HQP_ROBOT_STATE_EXE, "--urdf", "/nonexistent.urdf", "--domain", "86"});
  status = missing.wait(10s);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 1);
}

}  // namespace
