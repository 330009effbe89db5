// collision's block builder without DDS (components/collision/damper_block.cpp): the plane rows
// (default) and the witness rows equal geometry's, called here; each row name names one pair and
// one guest vertex, the same in every cycle; after a warm-up over a motion, build() calls no
// operator new; the config keys damper_rows / max_rows_per_pair.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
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
    geo::removeDisabledPairs(collision, srdf);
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
  cfg.urdf = "x.urdf";
  cfg.level = 0;
  cfg.plane.max_rows_per_pair = 0;
  EXPECT_THROW(c::check_collision_config(cfg), std::invalid_argument);
  cfg.plane.max_rows_per_pair = 1;
  EXPECT_NO_THROW(c::check_collision_config(cfg));
  std::filesystem::remove_all(dir);
}

}  // namespace
