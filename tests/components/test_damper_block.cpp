// collision's block builder without DDS (components/collision/damper_block.cpp): the plane rows
// (default) and the witness rows equal geometry's, called here; each row name names one pair and
// one guest vertex, the same in every cycle; after a warm-up over a motion, build() calls no
// operator new; the pairs up to the inclusion distance d_inc get rows, those beyond none; the
// config keys damper_rows / max_rows_per_pair / d_inc.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include <unistd.h>

#include "collision_config.hpp"
#include "damper_block.hpp"
#include "expect_block_rows.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "hqp/geometry/srdf.hpp"
#include "state_layout.hpp"
#include "operator_new_counter.hpp"

namespace {

namespace geo = hqp::geometry;
using hqp::components::DamperBlockBuilder;
using hqp::components::DamperRows;
using hqp_msgs::msg::ConstraintBlock;
using hqp_msgs::msg::RobotState;

const std::string kTalos = std::string(HQP_GEOMETRY_ROBOTS_DIR) + "/talos/";

struct Talos {
  Talos()
      : model(geo::loadModel(kTalos + "talos_reduced.urdf", {true})),
        srdf(geo::loadSrdf(kTalos + "talos.srdf")),
        collision(geo::loadCollisionModel(model, kTalos + "talos_reduced.urdf")),
        layout(model) {
    geo::removeDisabledPairs(model, collision, srdf);
    q0 = geo::groupStateConfiguration(model, srdf, "half_sitting");
  }
  // half_sitting with the left arm brought toward the torso by `s` (0..1) and the head turned.
  Eigen::VectorXd posture(double s) const {
    Eigen::VectorXd q = q0;
    q[model.joints[model.jointId("arm_left_2_joint")].idx_q] -= 0.15 + 0.25 * s;
    q[model.joints[model.jointId("arm_left_4_joint")].idx_q] -= 0.1 + 0.6 * s;
    q[model.joints[model.jointId("head_1_joint")].idx_q] += 0.2;
    return q;
  }
  RobotState state(const Eigen::VectorXd& q) const {
    RobotState m;
    layout.to_message(q, Eigen::VectorXd::Zero(model.nv), m);
    return m;
  }
  geo::Model model;
  geo::Srdf srdf;
  geo::CollisionModel collision;
  hqp::components::StateLayout layout;
  Eigen::VectorXd q0;
};

struct Row {
  Eigen::RowVectorXd J;
  double lb;
};

// The rows geometry gives for q, named here from the pair and the row info: name -> row.
std::map<std::string, Row> expected(const Talos& t, const Eigen::VectorXd& q, const geo::DamperParams& p,
                                    const DamperRows& kind) {
  geo::Data data(t.model);
  geo::CollisionData cdata(t.model, t.collision);
  geo::forwardKinematics(t.model, data, q);
  geo::computeDistances(t.model, data, t.collision, cdata, geo::DistanceOptions{p.d_i});
  const Eigen::Index cap = static_cast<Eigen::Index>(t.collision.pairs.size()) * kind.options.max_rows_per_pair;
  Eigen::MatrixXd A(cap, t.model.nv);
  Eigen::VectorXd lb(cap);
  std::vector<geo::PlaneRowInfo> info(static_cast<size_t>(cap));
  std::map<std::string, Row> out;
  auto pair_name = [&](int k) {
    const auto& pair = t.collision.pairs[cdata.distances[k].pair];
    return t.collision.bodies[pair.first].name + "|" + t.collision.bodies[pair.second].name;
  };
  if (kind.plane) {
    const int rows = geo::fillPlaneDamperRows(t.model, data, t.collision, cdata, p, kind.options, A, lb, info.data());
    for (int r = 0; r < rows; ++r) {
      const geo::PlaneRowInfo& in = info[r];
      const std::string name =
          pair_name(in.distance) + (in.guest == 0 ? "" : ":" + std::to_string(in.guest) + "v" + std::to_string(in.vertex));
      EXPECT_TRUE(out.emplace(name, Row{A.row(r), lb[r]}).second) << "duplicate " << name;
    }
  } else {
    for (int k = 0; k < cdata.num_active; ++k) {
      const geo::PairDistance& d = cdata.distances[k];
      if (d.distance <= p.d_i) out[pair_name(k)] = Row{d.J_d, -p.xi * (d.distance - p.d_s) / (p.d_i - p.d_s)};
    }
  }
  return out;
}

TEST(DamperBlock, PlaneAndWitnessRowsEqualGeometryAlongAMotion) {
  const Talos t;
  const geo::DamperParams p{0.05, 0.005, 0.8};
  DamperRows plane;  // defaults: plane rows, 4 per pair
  DamperRows witness;
  witness.plane = false;
  DamperBlockBuilder bp(t.model, t.collision, p, {"self_collision", 2, ""}, plane);
  DamperBlockBuilder bw(t.model, t.collision, p, {"self_collision", 2, ""}, witness);
  EXPECT_EQ(bp.row_capacity(), 4 * bp.pair_count());
  EXPECT_EQ(bw.row_capacity(), bw.pair_count());
  ConstraintBlock blk;  // reused, as the collision worker does
  int more = 0;
  for (double s = 0.0; s <= 1.0; s += 0.125) {
    SCOPED_TRACE("s = " + std::to_string(s));
    const Eigen::VectorXd q = t.posture(s);
    const RobotState st = t.state(q);
    std::string why;
    ASSERT_TRUE(bw.build(st, blk, &why)) << why;
    expectBlockRows(blk, expected(t, q, p, witness), t.model.nv, 1e-12);
    const uint32_t witness_rows = blk.rows();
    ASSERT_TRUE(bp.build(st, blk, &why)) << why;
    expectBlockRows(blk, expected(t, q, p, plane), t.model.nv, 1e-12);
    EXPECT_EQ(blk.id(), "self_collision");
    EXPECT_EQ(blk.level(), 2);
    EXPECT_GE(blk.rows(), witness_rows);
    EXPECT_LE(blk.rows(), 4u * witness_rows);
    more += blk.rows() > witness_rows;
  }
  EXPECT_GT(more, 0) << "no posture with several plane rows for a pair";
}

// A row name is the solver's row id (time warm start): it must name the same pair and the same
// guest vertex in every block. Along the motion, the name's row equals geometry's row for that
// pair and vertex (checked above at each step); here: the names parse to pair + vertex, a pair's
// rows carry its own name, and names persist from step to step where the pair stays in range.
TEST(DamperBlock, RowNamesAreStablePairAndVertexIds) {
  const Talos t;
  const geo::DamperParams p{0.05, 0.005, 1.0};
  DamperBlockBuilder b(t.model, t.collision, p, {"self_collision", 0, ""});
  ConstraintBlock blk;
  std::set<std::string> prev;
  int kept = 0;
  for (double s = 0.0; s <= 1.0; s += 0.01) {
    std::string why;
    ASSERT_TRUE(b.build(t.state(t.posture(s)), blk, &why)) << why;
    std::set<std::string> now(blk.row_names().begin(), blk.row_names().end());
    ASSERT_EQ(now.size(), blk.rows()) << "duplicate names";
    for (const std::string& n : now) {
      const size_t bar = n.find('|'), colon = n.find(':');
      ASSERT_NE(bar, std::string::npos) << n;
      if (colon != std::string::npos) {
        ASSERT_GE(n.size(), colon + 4) << n;
        EXPECT_TRUE(n[colon + 1] == '1' || n[colon + 1] == '2') << n;
        EXPECT_EQ(n[colon + 2], 'v') << n;
        EXPECT_NO_THROW((void)std::stoi(n.substr(colon + 3))) << n;
      }
      kept += prev.count(n);
    }
    prev = std::move(now);
  }
  EXPECT_GT(kept, 0);
}

TEST(DamperBlock, BuildDoesNotAllocateAfterWarmUp) {
  const Talos t;
  const geo::DamperParams p{0.05, 0.005, 1.0};
  // A motion without penetration (libccd's EPA, run for penetrating pairs, allocates in
  // geometry::computeDistances: geometry/README.md); the row count changes along it.
  std::vector<RobotState> states;
  for (double s = 0.0; s <= 0.36; s += 0.02) states.push_back(t.state(t.posture(s)));
  for (double s = 0.36; s >= 0.0; s -= 0.03) states.push_back(t.state(t.posture(s)));
  {
    hqp::components::StateLayout layout(t.model);
    geo::Data data(t.model);
    geo::CollisionData cdata(t.model, t.collision);
    Eigen::VectorXd q, v;
    for (const RobotState& st : states) {
      ASSERT_TRUE(layout.from_message(st, q, v, nullptr));
      geo::forwardKinematics(t.model, data, q);
      geo::computeDistances(t.model, data, t.collision, cdata, geo::DistanceOptions{p.d_i});
      for (int k = 0; k < cdata.num_active; ++k) ASSERT_GT(cdata.distances[k].distance, 0.0) << "penetration";
    }
  }
  for (const bool plane : {true, false}) {
    SCOPED_TRACE(plane ? "plane" : "witness");
    DamperRows kind;
    kind.plane = plane;
    DamperBlockBuilder b(t.model, t.collision, p, {"self_collision", 0, ""}, kind);
    ConstraintBlock blk;
    std::string why;
    std::vector<uint32_t> rows(3 * states.size());
    for (const RobotState& st : states) ASSERT_TRUE(b.build(st, blk, &why)) << why;  // warm-up
    const long before = hqp::test::operatorNewCount();
    size_t i = 0;
    for (int pass = 0; pass < 3; ++pass)
      for (const RobotState& st : states) {
        b.build(st, blk, &why);
        rows[i++] = blk.rows();
      }
    const long allocations = hqp::test::operatorNewCount() - before;
    EXPECT_GE(std::set<uint32_t>(rows.begin(), rows.end()).size(), 2u) << "the motion does not change the row count";
    EXPECT_EQ(allocations, 0);
  }
}

// The inclusion distance (d_inc >= d_i): every pair with d <= d_inc gets a row, a pair between
// d_i and d_inc with the same formula (looser than xi), a pair beyond d_inc none. The
// expectation is written here from each pair's distance (geometry::computePairDistance over all
// pairs), not from the row functions the builder calls.
TEST(DamperBlock, PairsUpToTheInclusionDistanceGetARowAndNoneBeyond) {
  const Talos t;
  geo::DamperParams p{0.05, 0.005, 1.0};
  p.d_inc = 0.12;
  const Eigen::VectorXd q = t.posture(0.25);
  geo::Data data(t.model);
  geo::CollisionData cdata(t.model, t.collision);
  geo::forwardKinematics(t.model, data, q);
  geo::updateGeometryPlacements(data, t.collision, cdata);
  std::map<std::string, double> within_di, between, beyond;  // pair name -> d
  geo::PairDistance pd;
  pd.J_d = Eigen::RowVectorXd::Zero(t.model.nv);
  std::map<std::string, Row> witness_expected;
  for (int k = 0; k < static_cast<int>(t.collision.pairs.size()); ++k) {
    geo::computePairDistance(t.model, data, t.collision, cdata, k, pd);
    const auto& pair = t.collision.pairs[static_cast<size_t>(k)];
    const std::string name = t.collision.bodies[pair.first].name + "|" + t.collision.bodies[pair.second].name;
    (pd.distance <= p.d_i ? within_di : pd.distance <= p.d_inc ? between : beyond)[name] = pd.distance;
    if (pd.distance <= p.d_inc) witness_expected[name] = Row{pd.J_d, -p.xi * (pd.distance - p.d_s) / (p.d_i - p.d_s)};
  }
  std::printf("posture: %zu pairs within d_i, %zu between d_i and d_inc, %zu beyond\n", within_di.size(),
              between.size(), beyond.size());
  ASSERT_GT(within_di.size(), 0u);
  ASSERT_GT(between.size(), 0u) << "the posture does not test d_inc";
  ASSERT_GT(beyond.size(), 0u);

  DamperRows witness;
  witness.plane = false;
  DamperBlockBuilder bw(t.model, t.collision, p, {"self_collision", 0, ""}, witness);
  ConstraintBlock blk;
  std::string why;
  ASSERT_TRUE(bw.build(t.state(q), blk, &why)) << why;
  // GJK runs here from other warm-start vertices than in the builder: equal to its tolerance.
  expectBlockRows(blk, witness_expected, t.model.nv, 1e-6);
  EXPECT_EQ(bw.active_pairs(), static_cast<int>(within_di.size()));
  EXPECT_EQ(bw.included_pairs(), static_cast<int>(within_di.size() + between.size()));
  for (uint32_t r = 0; r < blk.rows(); ++r) {
    if (between.count(blk.row_names()[r])) {
      EXPECT_LT(blk.lb()[r], -p.xi) << blk.row_names()[r] << ": not looser";
    }
  }

  // Plane rows: each pair up to d_inc has rows, none of a vertex farther than d_inc from the
  // host's plane (lb >= the bound of d_inc); none for the pairs beyond. (Every gap is >= d for an
  // exact distance, but GJK's d of leg_left_5_link|leg_right_5_link at half_sitting is 21 mm more
  // than its closest vertex pair, so the bound of d is not checked here.)
  DamperBlockBuilder bp(t.model, t.collision, p, {"self_collision", 0, ""});
  ASSERT_TRUE(bp.build(t.state(q), blk, &why)) << why;
  std::set<std::string> pairs_with_rows;
  const double lb_d_inc = -p.xi * (p.d_inc - p.d_s) / (p.d_i - p.d_s);
  for (uint32_t r = 0; r < blk.rows(); ++r) {
    const std::string& name = blk.row_names()[r];
    const std::string pair = name.substr(0, name.find(':'));
    pairs_with_rows.insert(pair);
    ASSERT_EQ(beyond.count(pair), 0u) << name << ": a row for a pair beyond d_inc";
    EXPECT_GE(blk.lb()[r], lb_d_inc - 1e-6) << name;
  }
  for (const auto& [pair, d] : between) EXPECT_EQ(pairs_with_rows.count(pair), 1u) << pair << " at " << d << " m: no row";
}

TEST(DamperBlock, ConfigKeysPickTheRows) {
  namespace c = hqp::components;
  const std::string dir = std::filesystem::temp_directory_path() / ("damper_block_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& body) {
    const std::string f = dir + "/c.json";
    std::ofstream(f) << body;
    return f;
  };
  c::CollisionConfig cfg;
  EXPECT_TRUE(cfg.plane_rows);
  EXPECT_EQ(cfg.plane.max_rows_per_pair, 4);
  c::load_collision_config(write(R"({"damper_rows": "witness", "max_rows_per_pair": 2})"), cfg);
  EXPECT_FALSE(cfg.plane_rows);
  EXPECT_EQ(cfg.plane.max_rows_per_pair, 2);
  c::load_collision_config(write(R"({"damper_rows": "plane"})"), cfg);
  EXPECT_TRUE(cfg.plane_rows);
  EXPECT_THROW(c::load_collision_config(write(R"({"damper_rows": "planes"})"), cfg), std::runtime_error);
  EXPECT_THROW(c::load_collision_config(write(R"({"max_rows_per_pair": 2.5})"), cfg), std::runtime_error);
  // An integer beyond int: get<int> wrapped 4294967297 to 1 (and 4294967296 as a level to 0).
  try {
    c::load_collision_config(write(R"({"max_rows_per_pair": 4294967297})"), cfg);
    ADD_FAILURE() << "4294967297 rows per pair taken as " << cfg.plane.max_rows_per_pair;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("max_rows_per_pair must be a whole number in [1, 1000], got 4294967297"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(c::load_collision_config(write(R"({"level": 4294967296})"), cfg), std::runtime_error);
  cfg.urdf = "x.urdf";
  cfg.level = 0;
  cfg.plane.max_rows_per_pair = 0;
  EXPECT_THROW(c::check_collision_config(cfg), std::invalid_argument);
  cfg.plane.max_rows_per_pair = 1;
  EXPECT_NO_THROW(c::check_collision_config(cfg));
  std::filesystem::remove_all(dir);
}

// d_inc: its default covers the block lag beyond d_i; read from the file; out of range (below
// d_i, not finite) refused with a message that names the key, as are d_i and d_s.
TEST(DamperBlock, InclusionDistanceIsReadAndChecked) {
  namespace c = hqp::components;
  const std::string dir = std::filesystem::temp_directory_path() / ("damper_block_inc_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string f = dir + "/c.json";
  c::CollisionConfig cfg;
  cfg.urdf = "x.urdf";
  cfg.level = 0;
  EXPECT_EQ(cfg.damper.d_inc, c::kDefaultInclusionDistance);
  EXPECT_GT(cfg.damper.d_inc, cfg.damper.d_i);
  EXPECT_NO_THROW(c::check_collision_config(cfg));
  std::ofstream(f) << R"({"d_i": 0.04, "d_inc": 0.2})";
  c::load_collision_config(f, cfg);
  EXPECT_EQ(cfg.damper.d_i, 0.04);
  EXPECT_EQ(cfg.damper.d_inc, 0.2);
  EXPECT_NO_THROW(c::check_collision_config(cfg));
  cfg.damper.d_inc = cfg.damper.d_i;  // d_inc = d_i: the rows of d_i alone, allowed
  EXPECT_NO_THROW(c::check_collision_config(cfg));
  auto refused = [&](const std::string& key) {
    try {
      c::check_collision_config(cfg);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(key) != std::string::npos
                 ? ::testing::AssertionSuccess()
                 : ::testing::AssertionFailure() << "message does not name " << key << ": " << e.what();
    }
    return ::testing::AssertionFailure() << "accepted";
  };
  const c::CollisionConfig good = cfg;
  cfg.damper.d_inc = 0.03;  // below d_i 0.04
  EXPECT_TRUE(refused("d_inc"));
  cfg.damper.d_inc = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(refused("d_inc"));
  cfg.damper.d_inc = std::numeric_limits<double>::infinity();  // every pair, every cycle
  EXPECT_TRUE(refused("d_inc"));
  cfg = good;
  cfg.damper.d_s = 0.04;  // = d_i
  EXPECT_TRUE(refused("d_i"));
  cfg = good;
  cfg.damper.d_s = -0.001;
  EXPECT_TRUE(refused("d_s"));
  cfg = good;
  cfg.damper.xi = 0;
  EXPECT_TRUE(refused("xi"));
  // In the file: a wrong type names the file (nlohmann's message names the type).
  std::ofstream(f) << R"({"d_inc": "0.1"})";
  try {
    c::load_collision_config(f, cfg);
    ADD_FAILURE() << "a string d_inc accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
