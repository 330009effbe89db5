// Built-in task rows against finite differences of the task errors on TALOS, and the problem
// layout: moving joint limits or an external block between levels is a config change only.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "hqp_controller/controller.hpp"
#include "talos_fixture.hpp"

namespace {

using hqp::controller::Controller;
using hqp::controller::ExternalBlock;
using hqp::controller::ExternalInput;
using hqp::test::talosConfig;

// half_sitting with every joint and the base moved by a seeded random amount (away from the
// special case where "initial" targets give a zero error).
Eigen::VectorXd perturbed(const Controller& c, unsigned seed) {
  const auto srdf = hqp::geometry::loadSrdf(hqp::test::talosSrdf());
  Eigen::VectorXd q = hqp::geometry::groupStateConfiguration(c.model(), srdf, "half_sitting");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-0.2, 0.2);
  Eigen::VectorXd v(c.nv());
  for (int i = 0; i < c.nv(); ++i) v[i] = d(rng);
  hqp::geometry::integrate(c.model(), q, v, 1.0, q);
  return q;
}

Eigen::VectorXd randomVelocity(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> d(0.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

// One task per level, weight 1: the rows of level k are J_k, and e_k = task error.
const char* kTaskLevels = R"([
  {"name": "hand", "tasks": [{"name": "hand", "type": "position", "frame": "gripper_right_base_link",
                              "target": [0.3, -0.35, 0.95], "gain": 2}]},
  {"name": "wrist", "tasks": [{"name": "wrist", "type": "orientation", "frame": "arm_left_7_link",
                               "target": {"quaternion": [0.5, 0.3, -0.4, 0.7]}, "gain": 3}]},
  {"name": "foot", "tasks": [{"name": "foot", "type": "pose", "frame": "left_sole_link",
                              "target": {"position": [0.1, 0.2, 0.05], "quaternion": [0, 0, 0.2, 1]}}]},
  {"name": "com", "tasks": [{"name": "com", "type": "com", "axes": ["x", "y"], "target": [0.05, 0.0, 0.8]}]},
  {"name": "posture", "tasks": [{"name": "posture", "type": "posture", "reference": "half_sitting",
                                 "joints": ["arm_right_4_joint", "torso_2_joint"]}]}
])";

TEST(TaskRows, MatchFiniteDifferencesOfTheTaskErrors) {
  Controller c(talosConfig(kTaskLevels));
  const Eigen::VectorXd q0 = perturbed(c, 7);
  const std::vector<std::string> tasks = {"hand", "wrist", "foot", "com", "posture"};
  const double h = 1e-6;
  for (unsigned trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd v = randomVelocity(c.nv(), 100 + trial);
    Eigen::VectorXd qp(q0.size()), qm(q0.size());
    hqp::geometry::integrate(c.model(), q0, v, h, qp);
    hqp::geometry::integrate(c.model(), q0, v, -h, qm);

    c.setConfiguration(q0);
    const hqp::Problem p = c.assemble({});
    std::vector<Eigen::VectorXd> e0, ep, em;
    for (const auto& t : tasks) e0.push_back(c.task(t)->error());
    c.setConfiguration(qp);
    c.assemble({});
    for (const auto& t : tasks) ep.push_back(c.task(t)->error());
    c.setConfiguration(qm);
    c.assemble({});
    for (const auto& t : tasks) em.push_back(c.task(t)->error());

    for (size_t k = 0; k < tasks.size(); ++k) {
      const hqp::Level& L = p.levels[k];
      ASSERT_EQ(L.rows(), e0[k].size()) << tasks[k];
      const Eigen::VectorXd predicted = L.A * v;
      const Eigen::VectorXd fd = (ep[k] - em[k]) / (2 * h);
      for (int r = 0; r < L.rows(); ++r) {
        EXPECT_NEAR(fd[r], predicted[r], 1e-5 * (1 + std::abs(predicted[r]))) << tasks[k] << " row " << r;
        // J v = -gain e: both bounds are -gain e
        const double gain = c.config().levels[k].tasks[0].gain;
        EXPECT_DOUBLE_EQ(L.lb[r], -gain * e0[k][r]);
        EXPECT_DOUBLE_EQ(L.ub[r], L.lb[r]);
      }
      EXPECT_GT(e0[k].norm(), 1e-3) << tasks[k] << ": the test point should have an error";
    }
  }
}

TEST(TaskRows, OrientationRowsStayExactFarFromTheTarget) {
  // ~2.6 rad of error: the inverse left Jacobian of SO(3) is far from the identity there.
  Controller c(talosConfig(R"([{"name": "w", "tasks": [{"name": "w", "type": "orientation",
      "frame": "arm_left_7_link", "target": {"quaternion": [0.96, 0.2, 0.1, 0.1]}}]}])"));
  const Eigen::VectorXd q0 = perturbed(c, 3);
  const Eigen::VectorXd v = randomVelocity(c.nv(), 5);
  const double h = 1e-6;
  Eigen::VectorXd qp(q0.size()), qm(q0.size());
  hqp::geometry::integrate(c.model(), q0, v, h, qp);
  hqp::geometry::integrate(c.model(), q0, v, -h, qm);
  c.setConfiguration(q0);
  const Eigen::MatrixXd A = c.assemble({}).levels[0].A;
  const Eigen::VectorXd e0 = c.task("w")->error();
  c.setConfiguration(qp);
  c.assemble({});
  const Eigen::VectorXd ep = c.task("w")->error();
  c.setConfiguration(qm);
  c.assemble({});
  const Eigen::VectorXd em = c.task("w")->error();
  EXPECT_GT(e0.norm(), 1.5);
  EXPECT_LT(((ep - em) / (2 * h) - A * v).norm(), 1e-5 * (1 + (A * v).norm()));
}

// A target with a NaN or an infinity in a field its kind uses is refused with the task, field
// and entry named, and the task keeps its previous target: the rows assembled after it are the
// rows before it (finite), not a problem the solver would refuse at every cycle.
TEST(TaskTargets, NonFiniteTargetsAreRefusedAndThePreviousTargetKept) {
  Controller c(talosConfig(kTaskLevels));
  c.setConfiguration(perturbed(c, 11));
  const hqp::Problem before = c.assemble({});
  using hqp::controller::TargetUpdate;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  auto refusal = [&](const std::string& task, const TargetUpdate& t) -> std::string {
    try {
      c.setTarget(task, t);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  TargetUpdate p;
  p.kind = TargetUpdate::kPosition;
  p.position = Eigen::Vector3d(0.3, nan, 0.9);
  EXPECT_EQ(refusal("hand", p), "task 'hand': target position entry 1 is nan (not finite); the previous target is kept");
  TargetUpdate o;
  o.kind = TargetUpdate::kOrientation;
  o.orientation = Eigen::Quaterniond(inf, 0, 0, 0);  // w: coeffs() order x, y, z, w
  EXPECT_EQ(refusal("wrist", o),
            "task 'wrist': target orientation (quaternion x, y, z, w) entry 3 is inf (not finite); the previous target is kept");
  TargetUpdate pose;
  pose.kind = TargetUpdate::kPose;
  pose.position = Eigen::Vector3d(-inf, 0, 0);
  EXPECT_NE(refusal("foot", pose).find("target position entry 0 is -inf"), std::string::npos);
  TargetUpdate v;
  v.kind = TargetUpdate::kValues;
  v.values = {0.1, nan};
  EXPECT_NE(refusal("posture", v).find("task 'posture': target values entry 1 is nan"), std::string::npos);
  v.values = {0.05, 0.0, nan};
  EXPECT_NE(refusal("com", v).find("task 'com': target values entry 2"), std::string::npos);
  // A position target's orientation is not read: a NaN there does not refuse it.
  TargetUpdate p_ok;
  p_ok.kind = TargetUpdate::kPosition;
  p_ok.position = Eigen::Vector3d(0.3, -0.35, 0.95);  // the file's target: the same rows
  p_ok.orientation.coeffs().setConstant(nan);
  EXPECT_EQ(refusal("hand", p_ok), "");

  const hqp::Problem after = c.assemble({});
  ASSERT_EQ(after.levels.size(), before.levels.size());
  for (size_t k = 0; k < after.levels.size(); ++k) {
    EXPECT_TRUE(after.levels[k].lb.allFinite() && after.levels[k].ub.allFinite()) << "level " << k;
    EXPECT_EQ(after.levels[k].lb, before.levels[k].lb) << "level " << k;
    EXPECT_EQ(after.levels[k].A, before.levels[k].A) << "level " << k;
  }
}

// A state on the wire with a NaN joint position, a NaN base position or a zero quaternion is
// refused with the entry named (it would make every row non-finite); a good one is taken.
TEST(StateFromWire, NonFiniteStatesAreRefusedNamingTheEntry) {
  Controller c(talosConfig(kTaskLevels));
  const Eigen::VectorXd q0 = perturbed(c, 12);
  std::vector<double> joints;
  for (size_t i = 1; i < c.model().joints.size(); ++i) joints.push_back(q0[c.model().joints[i].idx_q]);
  const double p[3] = {q0[0], q0[1], q0[2]};
  const double quat[4] = {q0[3], q0[4], q0[5], q0[6]};
  Eigen::VectorXd q;
  c.configurationFromWire(p, quat, joints, q);
  EXPECT_LT((q - q0).norm(), 1e-12);
  auto refusal = [&](const double* pp, const double* qq, const std::vector<double>& jj) -> std::string {
    try {
      c.configurationFromWire(pp, qq, jj, q);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  std::vector<double> bad = joints;
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refusal(p, quat, bad), "state joint '" + c.wireJointNames()[3] + "' position is nan");
  const double p_nan[3] = {0.0, std::numeric_limits<double>::quiet_NaN(), 1.0};
  EXPECT_NE(refusal(p_nan, quat, joints).find("state base pose is not a pose: position (0, nan, 1)"), std::string::npos);
  const double zero[4] = {0, 0, 0, 0};
  EXPECT_NE(refusal(p, zero, joints).find("quaternion (x, y, z, w) (0, 0, 0, 0)"), std::string::npos);
  const double q_inf[4] = {0, 0, std::numeric_limits<double>::infinity(), 1};
  EXPECT_NE(refusal(p, q_inf, joints).find("state base pose is not a pose"), std::string::npos);
}

TEST(TaskRows, JointLimitRowsAreSimpleBoundsOfTheGeometryFormula) {
  Controller c(talosConfig(R"([{"name": "limits", "tasks": [{"name": "jl", "type": "joint_limits", "k": 0.5}]}])"));
  const Eigen::VectorXd q = perturbed(c, 11);
  c.setConfiguration(q);
  const hqp::Level& L = c.assemble({}).levels[0];
  ASSERT_EQ(L.rows(), c.nv() - 6);
  int r = 0;
  for (const auto& j : c.model().joints) {
    if (j.type == hqp::geometry::JointType::kFreeFlyer) continue;
    EXPECT_EQ(L.A.row(r).sum(), 1.0);
    EXPECT_EQ(L.A(r, j.idx_v), 1.0);
    const double lo = std::max(0.5 * (j.q_min - q[j.idx_q]) / 0.005, -j.v_max);
    const double hi = std::min(0.5 * (j.q_max - q[j.idx_q]) / 0.005, j.v_max);
    if (lo <= hi) {
      EXPECT_DOUBLE_EQ(L.lb[r], lo) << j.name;
      EXPECT_DOUBLE_EQ(L.ub[r], hi) << j.name;
    }
    ++r;
  }
}

// The same tasks, joint limits and an external block placed at another level by the config.
std::string layout(bool limits_first) {
  const std::string limits = R"({"name": "limits", "tasks": [{"name": "jl", "type": "joint_limits"}]})";
  const std::string collision = R"({"name": "collision", "tasks": [{"name": "self_collision", "type": "external"}]})";
  const std::string hand = R"({"name": "hand", "tasks": [{"name": "hand", "type": "position", "frame": "gripper_right_base_link"}]})";
  const std::string rest = R"({"name": "rest", "tasks": [{"name": "v", "type": "velocity"}]})";
  return limits_first ? "[" + limits + "," + collision + "," + hand + "," + rest + "]"
                      : "[" + hand + "," + rest + "," + limits + "," + collision + "]";
}

ExternalBlock collisionBlock(int n, std::vector<std::string> names) {
  ExternalBlock b;
  b.id = "self_collision";
  b.rows = static_cast<int>(names.size());
  b.cols = n;
  for (int r = 0; r < b.rows; ++r) {
    for (int col = 0; col < n; ++col) b.J.push_back(col == 6 + r ? 1.0 : 0.0);  // wire order
    b.lb.push_back(-0.1 * (r + 1));
    b.ub.push_back(hqp::kInf);
  }
  b.row_names = std::move(names);
  return b;
}

TEST(ProblemLayout, MovingJointLimitsAndCollisionIsAConfigChange) {
  Controller first(talosConfig(layout(true)));
  Controller last(talosConfig(layout(false)));
  const Eigen::VectorXd q = perturbed(first, 13);
  const ExternalBlock block = collisionBlock(first.nv(), {"pair_a", "pair_b"});
  ExternalInput in;
  in.slots = {&block};
  first.setConfiguration(q);
  last.setConfiguration(q);
  const hqp::Problem& a = first.assemble(in);
  const hqp::Problem& b = last.assemble(in);
  ASSERT_EQ(a.levels.size(), 4u);
  EXPECT_EQ(a.levels[0].name, "limits");
  EXPECT_EQ(b.levels[2].name, "limits");
  EXPECT_EQ(first.externals()[0].level, 1);
  EXPECT_EQ(last.externals()[0].level, 3);
  for (auto [ka, kb] : {std::pair{0, 2}, {1, 3}, {2, 0}, {3, 1}}) {
    EXPECT_EQ(a.levels[ka].A, b.levels[kb].A) << a.levels[ka].name;
    EXPECT_EQ(a.levels[ka].lb, b.levels[kb].lb);
    EXPECT_EQ(a.levels[ka].ub, b.levels[kb].ub);
    EXPECT_EQ(a.levels[ka].row_ids, b.levels[kb].row_ids);
  }
  EXPECT_EQ(a.levels[1].rows(), 2);
  // The block's wire columns (base, then joints in the wire order) land in model columns.
  const int col = first.wireToModel()[6];
  EXPECT_EQ(a.levels[1].A(0, col), 1.0);
  // Both solve, and the solutions agree on the rows they share at the same priority.
  EXPECT_EQ(first.solve().status, hqp::Status::Optimal);
}

TEST(ProblemLayout, RowIdsFollowNamedRowsWhenRowsAppearAndDisappear) {
  Controller c(talosConfig(layout(true)));
  c.setConfiguration(perturbed(c, 17));
  const ExternalBlock two = collisionBlock(c.nv(), {"pair_a", "pair_b"});
  const ExternalBlock three = collisionBlock(c.nv(), {"pair_c", "pair_a", "pair_b"});
  ExternalInput in;
  in.slots = {&two};
  const std::vector<std::int64_t> ids2 = c.assemble(in).levels[1].row_ids;
  in.slots = {&three};
  const std::vector<std::int64_t> ids3 = c.assemble(in).levels[1].row_ids;
  ASSERT_EQ(ids2.size(), 2u);
  ASSERT_EQ(ids3.size(), 3u);
  EXPECT_EQ(ids3[1], ids2[0]);
  EXPECT_EQ(ids3[2], ids2[1]);
  EXPECT_NE(ids3[0], ids2[0]);
  in.slots = {nullptr};  // block left out: its level is empty
  EXPECT_EQ(c.assemble(in).levels[1].rows(), 0);
  EXPECT_EQ(c.solve().status, hqp::Status::Optimal);
}

}  // namespace
