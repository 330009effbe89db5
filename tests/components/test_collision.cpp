// collision as a real process: for a state published by the test, the block it answers with has
// the rows that geometry computes in the test process for the same configuration (TALOS
// half_sitting, slightly perturbed, with an obstacle), the state's seq, and a block is
// published even when no pair is within range (Panda at rest: 0 rows).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <thread>

#include "child_process.hpp"
#include "collision_config.hpp"
#include "component_support.hpp"
#include "expect_block_rows.hpp"
#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/distance.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "hqp/geometry/srdf.hpp"
#include "hqp_dds/endpoints.hpp"
#include "hqp_dds/qos.hpp"
#include "hqp_dds/stamp.hpp"
#include "hqp_dds/topics.hpp"
#include "state_layout.hpp"

namespace {

using namespace std::chrono_literals;
namespace geo = hqp::geometry;
using hqp::msg::ConstraintBlock;
using hqp::msg::RobotState;
using Blocks = std::vector<ConstraintBlock>;

const std::string kRobots = HQP_GEOMETRY_ROBOTS_DIR;

struct ExpectedRow {
  Eigen::RowVectorXd J;
  double lb;
};

// The damper rows computed here, independently of the collision process (same geometry calls;
// the names written from their format, docs/components.md): name -> row. plane: the
// supporting-plane rows (collision's default, at most 4 per pair); else one witness row per pair,
// its bound written from the formula.
std::map<std::string, ExpectedRow> expected_rows(const geo::Model& model, const geo::CollisionModel& cm,
                                                 const Eigen::VectorXd& q, double d_i, double d_s, double xi,
                                                 double d_inc, bool plane = true) {
  geo::Data data(model);
  geo::CollisionData cdata(model, cm);
  geo::forwardKinematics(model, data, q);
  geo::computeDistances(model, data, cm, cdata, geo::DistanceOptions{d_inc});
  auto pair_name = [&](int k) {
    const auto& pair = cm.pairs[cdata.distances[k].pair];
    return cm.bodies[pair.first].name + "|" + cm.bodies[pair.second].name;
  };
  std::map<std::string, ExpectedRow> rows;
  if (plane) {
    const geo::PlaneDamperOptions options;  // max_rows_per_pair 4
    const Eigen::Index cap = static_cast<Eigen::Index>(cm.pairs.size()) * options.max_rows_per_pair;
    Eigen::MatrixXd A(cap, model.nv);
    Eigen::VectorXd lb(cap);
    std::vector<geo::PlaneRowInfo> info(static_cast<size_t>(cap));
    const int n = geo::fillPlaneDamperRows(model, data, cm, cdata, geo::DamperParams{d_i, d_s, xi, d_inc}, options, A, lb,
                                           info.data());
    for (int r = 0; r < n; ++r) {
      const geo::PlaneRowInfo& in = info[r];
      rows[pair_name(in.distance) +
           (in.guest == 0 ? "" : ":" + std::to_string(in.guest) + "v" + std::to_string(in.vertex))] =
          ExpectedRow{A.row(r), lb[r]};
    }
    return rows;
  }
  for (int k = 0; k < cdata.num_active; ++k) {
    const geo::PairDistance& d = cdata.distances[k];
    if (d.distance > d_inc) continue;
    rows[pair_name(k)] = ExpectedRow{d.J_d, -xi * (d.distance - d_s) / (d_i - d_s)};
  }
  return rows;
}

// The test's side of the graph: a state writer and a block reader.
struct Graph {
  Graph(int domain, const std::vector<std::string>& collision_args)
      : opts(hqp::dds::options_from_env()), dir(hqp::test::make_temp_dir("collision_test")),
        log(dir + "/collision.log") {
    opts.domain_id = domain;
    opts.ns = hqp::test::unique_namespace("collision_test");
    std::vector<std::string> argv{HQP_COLLISION_EXE, "--domain", std::to_string(domain), "--namespace", opts.ns};
    argv.insert(argv.end(), collision_args.begin(), collision_args.end());
    child = std::make_unique<hqp::test::ChildProcess>(hqp::test::with_log(argv, log));
    participant = std::make_unique<hqp::dds::Participant>(opts, "collision_test");
    states = std::make_unique<hqp::dds::Writer<RobotState>>(
        *participant, participant->topic_name(hqp::dds::topics::robot_state), hqp::dds::stream_writer_qos());
    blocks = std::make_unique<hqp::dds::Reader<ConstraintBlock>>(
        *participant, participant->topic_name(hqp::dds::topics::constraint_blocks),
        hqp::dds::stream_reader_qos(hqp::dds::kUntimed), &collector);
  }
  ~Graph() {
    blocks.reset();
    states.reset();
    participant.reset();
    child.reset();
    hqp::test::clean_shm();
  }

  // Publishes `state` with seq 1, 2, ... at 100 Hz (best effort: one sample may be lost) until
  // a block answers one of them; returns that block and sets *answered to its state.
  ConstraintBlock exchange(RobotState state, RobotState* answered) {
    EXPECT_TRUE(states->wait_for_matched(1, 20s)) << "collision reads no state; log:\n" << hqp::test::read_text(log);
    EXPECT_TRUE(blocks->wait_for_matched(1, 20s)) << "no block writer";
    std::map<uint64_t, RobotState> sent;
    const auto end = std::chrono::steady_clock::now() + 20s;
    auto next = std::chrono::steady_clock::now();
    for (uint64_t seq = 1; std::chrono::steady_clock::now() < end; ++seq) {
      state.seq(seq);
      state.header().stamp(hqp::dds::now_stamp());
      sent[seq] = state;
      states->write(state);
      next += 10ms;
      const auto timeout = std::chrono::duration_cast<std::chrono::milliseconds>(next - std::chrono::steady_clock::now());
      if (collector.wait([](const Blocks& b) { return !b.empty(); }, std::max(timeout, 0ms))) break;
    }
    const Blocks got = collector.samples();
    if (got.empty()) {
      ADD_FAILURE() << "no block; log:\n" << hqp::test::read_text(log);
      return {};
    }
    const auto it = sent.find(got.front().state_seq());
    EXPECT_NE(it, sent.end()) << "block for a state seq never sent: " << got.front().state_seq();
    if (it != sent.end()) *answered = it->second;
    return got.front();
  }

  hqp::dds::DdsOptions opts;
  std::string dir, log;
  hqp::test::Collector<ConstraintBlock> collector;
  std::unique_ptr<hqp::test::ChildProcess> child;
  std::unique_ptr<hqp::dds::Participant> participant;
  std::unique_ptr<hqp::dds::Writer<RobotState>> states;
  std::unique_ptr<hqp::dds::Reader<ConstraintBlock>> blocks;
};

TEST(Collision, BlockRowsMatchGeometryForTheState) {
  const std::string urdf = kRobots + "/talos/talos_reduced.urdf";
  const std::string srdf_path = kRobots + "/talos/talos.srdf";
  const double d_i = 0.05, d_s = 0.005, xi = 0.8, d_inc = 0.1;
  const geo::Model model = geo::loadModel(urdf, {true});
  const geo::Srdf srdf = geo::loadSrdf(srdf_path);
  Eigen::VectorXd q = geo::groupStateConfiguration(model, srdf, "half_sitting");
  // A small perturbation: the left arm toward the torso, the head turned.
  q[model.joints[model.jointId("arm_left_2_joint")].idx_q] -= 0.15;
  q[model.joints[model.jointId("arm_left_4_joint")].idx_q] -= 0.1;
  q[model.joints[model.jointId("head_1_joint")].idx_q] += 0.2;

  // An obstacle (ball) 4 cm beside the left wrist, written to the test's folder.
  geo::Data data(model);
  geo::forwardKinematics(model, data, q);
  const Eigen::Vector3d p = data.X_WF[model.frameId("arm_left_7_link")].translation();
  const std::string obstacles = hqp::test::make_temp_dir("collision_obstacles") + "/obstacles.json";
  {
    std::ofstream out(obstacles);
    out << "{\"obstacles\": [{\"name\": \"ball\", \"type\": \"sphere\", \"radius\": 0.05, \"xyz\": ["
        << p.x() << ", " << p.y() + 0.13 << ", " << p.z() << "]}]}\n";
  }
  Graph g(87, {"--urdf", urdf, "--srdf", srdf_path, "--free-flyer", "--level", "2", "--id", "self_collision",
               "--d-i", "0.05", "--d-s", "0.005", "--xi", "0.8", "--d-inc", "0.1", "--obstacles", obstacles});

  geo::CollisionModel cm = geo::loadCollisionModel(model, urdf);
  geo::removeDisabledPairs(model, cm, srdf);
  geo::loadObstacles(cm, obstacles);
  const auto expected = expected_rows(model, cm, q, d_i, d_s, xi, d_inc);
  ASSERT_GT(expected.size(), 0u) << "the test posture has no pair within d_i";
  int obstacle_rows = 0, beyond_d_i = 0;
  for (const auto& [name, row] : expected) {
    obstacle_rows += name.find("ball") != std::string::npos;
    beyond_d_i += row.lb < -xi;  // g > d_i: a row that only --d-inc gives
  }
  const size_t pairs = expected_rows(model, cm, q, d_i, d_s, xi, d_inc, false).size();
  std::printf("expected %zu plane rows of %zu pairs, %d with the obstacle, %d beyond d_i\n", expected.size(), pairs,
              obstacle_rows, beyond_d_i);
  EXPECT_GT(expected.size(), pairs) << "no pair with several plane rows: the test does not tell plane from witness";
  EXPECT_GT(beyond_d_i, 0) << "no row beyond d_i: the test does not check --d-inc";

  const hqp::components::StateLayout layout(model);
  RobotState state;
  layout.to_message(q, Eigen::VectorXd::Zero(model.nv), state);
  RobotState answered;
  const ConstraintBlock b = g.exchange(state, &answered);

  EXPECT_EQ(b.id(), "self_collision");
  EXPECT_EQ(b.level(), 2);
  EXPECT_EQ(b.level_name(), "");
  EXPECT_EQ(b.state_seq(), answered.seq());
  EXPECT_EQ(b.header().stamp().sec(), answered.header().stamp().sec());
  EXPECT_EQ(b.header().stamp().nanosec(), answered.header().stamp().nanosec());
  expectBlockRows(b, expected, model.nv, 1e-9);
}

TEST(Collision, PublishesAnEmptyBlockWhenNothingIsInRange) {
  // The Panda config file, with the level overridden by name on the command line (and the
  // witness rows picked by flag).
  Graph g(88, {"--config", std::string(HQP_COMPONENTS_CONFIG_DIR) + "/collision_panda.json", "--level",
               "collision", "--id", "panda_collision", "--damper-rows", "witness"});
  const std::string urdf = kRobots + "/panda/panda.urdf";
  const geo::Model model = geo::loadModel(urdf, {false});
  const Eigen::VectorXd q = geo::groupStateConfiguration(model, geo::loadSrdf(kRobots + "/panda/panda.srdf"), "default");
  geo::CollisionModel cm = geo::loadCollisionModel(model, urdf);
  geo::removeDisabledPairs(model, cm, geo::loadSrdf(kRobots + "/panda/panda.srdf"));
  hqp::components::CollisionConfig cfg;  // the file's damper settings, as the process reads them
  hqp::components::load_collision_config(std::string(HQP_COMPONENTS_CONFIG_DIR) + "/collision_panda.json", cfg);
  ASSERT_EQ(expected_rows(model, cm, q, cfg.damper.d_i, cfg.damper.d_s, cfg.damper.xi, cfg.damper.d_inc, false).size(), 0u)
      << "the posture is not free up to d_inc " << cfg.damper.d_inc;

  const hqp::components::StateLayout layout(model);
  RobotState state;
  layout.to_message(q, Eigen::VectorXd::Zero(model.nv), state);
  RobotState answered;
  const ConstraintBlock b = g.exchange(state, &answered);
  EXPECT_EQ(b.id(), "panda_collision");
  EXPECT_EQ(b.level(), -1);
  EXPECT_EQ(b.level_name(), "collision");
  EXPECT_EQ(b.state_seq(), answered.seq());
  EXPECT_EQ(b.rows(), 0u);
  EXPECT_EQ(b.cols(), static_cast<uint32_t>(model.nv));
  EXPECT_TRUE(b.J().empty() && b.lb().empty() && b.ub().empty() && b.row_names().empty());
}

TEST(Collision, RefusesAStateOfAnotherRobotWithALoggedReason) {
  const std::string urdf = kRobots + "/panda/panda.urdf";
  Graph g(90, {"--urdf", urdf, "--level", "0"});
  RobotState wrong;  // 2 joints of another robot
  wrong.name({"a", "b"});
  wrong.position({0.0, 0.0});
  wrong.velocity({0.0, 0.0});
  ASSERT_TRUE(g.states->wait_for_matched(1, 20s));
  const auto end = std::chrono::steady_clock::now() + 20s;
  bool logged = false;
  for (uint64_t seq = 1; !logged && std::chrono::steady_clock::now() < end; ++seq) {
    wrong.seq(seq);
    g.states->write(wrong);
    logged = hqp::test::count_lines_with(g.log, "ignored: state has 2 joints") > 0;
    if (!logged) std::this_thread::sleep_for(10ms);  // the publishing clock
  }
  EXPECT_TRUE(logged) << hqp::test::read_text(g.log);
  EXPECT_EQ(g.collector.size(), 0u) << "a block for a state that does not fit";
}

}  // namespace
