// Signed distances against analytic formulas (sphere-sphere, capsule-capsule), witness points,
// normals, distance Jacobians by finite differences (apart, near contact, in penetration), and
// the velocity-damper rows (also between d_i and the inclusion distance d_inc).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/distance.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "robots.hpp"

using namespace hqp::geometry;

namespace {

/// Closest distance between segments [p0, p1] and [q0, q1] (clamped parametric minimisation).
double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                       const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r), c = d1.dot(r), b = d1.dot(d2);
  const double denom = a * e - b * b;
  double s = denom > 1e-14 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1.0) {
    t = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

struct Scene {
  Model model = loadModel(test::dataDir() + "/planar_2link.urdf");
  CollisionModel collision = loadCollisionModel(model, test::dataDir() + "/planar_2link.urdf");
};

Eigen::Isometry3d pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& r) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = r.toRotationMatrix();
  X.translation() = p;
  return X;
}

/// A plate (0.3 x 0.05 x 0.05 box) on joint2, x in [1.25, 1.55] at q = 0, its bottom face at
/// y = -0.025, and a wall (1.0 x 0.1 x 0.5 box) whose top face is `gap` below it, parallel.
/// Returns the plate's body index.
int addPlateAboveWall(Scene& s, double gap) {
  ShapeSpec plate;
  plate.type = ShapeType::kBox;
  plate.box_size = Eigen::Vector3d(0.3, 0.05, 0.05);
  CollisionBody body;
  body.name = "plate";
  body.joint = s.model.jointId("joint2");
  body.X_JG = pose(Eigen::Vector3d(0.4, 0.0, 0.0), Eigen::Quaterniond::Identity());
  makeGeometry(plate, body);
  s.collision.bodies.push_back(body);
  const int plate_id = static_cast<int>(s.collision.bodies.size()) - 1;
  ShapeSpec wall;
  wall.type = ShapeType::kBox;
  wall.box_size = Eigen::Vector3d(1.0, 0.1, 0.5);
  addObstacle(s.collision, "wall", wall, pose(Eigen::Vector3d(1.4, -0.025 - gap - 0.05, 0.1), Eigen::Quaterniond::Identity()));
  return plate_id;
}

/// FD check of J_d for pair k at q.
void checkDistanceJacobian(const Model& m, const CollisionModel& c, const Eigen::VectorXd& q, int k,
                           double tol, const std::string& where) {
  Data d(m);
  CollisionData cd(m, c);
  PairDistance at, plus, minus;
  at.J_d = plus.J_d = minus.J_d = Eigen::RowVectorXd::Zero(m.nv);
  forwardKinematics(m, d, q);
  updateGeometryPlacements(d, c, cd);
  computePairDistance(m, d, c, cd, k, at);
  const double eps = 1e-6;
  for (int i = 0; i < m.nv; ++i) {
    forwardKinematics(m, d, test::perturb(m, q, i, eps));
    updateGeometryPlacements(d, c, cd);
    computePairDistance(m, d, c, cd, k, plus);
    forwardKinematics(m, d, test::perturb(m, q, i, -eps));
    updateGeometryPlacements(d, c, cd);
    computePairDistance(m, d, c, cd, k, minus);
    const double fd = (plus.distance - minus.distance) / (2 * eps);
    EXPECT_NEAR(at.J_d[i], fd, tol) << where << " d = " << at.distance << " column " << i;
  }
}

}  // namespace

TEST(DistancePrimitives, SphereSphereAnalytic) {
  Scene s;
  ShapeSpec ball;
  ball.type = ShapeType::kSphere;
  ball.radius = 0.2;
  const Eigen::Vector3d c_obs(1.2, 0.35, 0.1);
  addObstacle(s.collision, "ball", ball, pose(c_obs, Eigen::Quaterniond::Identity()));
  const int sphere = s.collision.bodyId("link2");
  int pair = -1;
  for (size_t k = 0; k < s.collision.pairs.size(); ++k)
    if (s.collision.pairs[k].first == sphere && s.collision.pairs[k].second == s.collision.bodyId("ball")) pair = k;
  ASSERT_GE(pair, 0);
  Data d(s.model);
  CollisionData cd(s.model, s.collision);
  PairDistance out;
  out.J_d = Eigen::RowVectorXd::Zero(s.model.nv);
  int penetrating = 0;
  for (double q2 = -1.5; q2 <= 1.5; q2 += 0.05) {
    Eigen::VectorXd q(3);
    q << 0.0, q2, 0.0;
    forwardKinematics(s.model, d, q);
    updateGeometryPlacements(d, s.collision, cd);
    computePairDistance(s.model, d, s.collision, cd, pair, out);
    const Eigen::Vector3d c_link = d.X_WJ[1] * Eigen::Vector3d(0.4, 0, 0);
    const double expected = (c_link - c_obs).norm() - 0.3;
    EXPECT_NEAR(out.distance, expected, 1e-12) << "q2 = " << q2;
    const Eigen::Vector3d n_expected = (c_link - c_obs).normalized();
    EXPECT_LT((out.n_W - n_expected).norm(), 1e-12) << "q2 = " << q2;
    EXPECT_LT((out.p_W1 - (c_link - 0.1 * n_expected)).norm(), 1e-12);
    EXPECT_LT((out.p_W2 - (c_obs + 0.2 * n_expected)).norm(), 1e-12);
    penetrating += expected < 0 ? 1 : 0;
  }
  EXPECT_GT(penetrating, 3);  // the sweep goes through contact
}

TEST(DistancePrimitives, CapsuleCapsuleAnalytic) {
  Scene s;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int apart = 0, inside = 0;
  for (int trial = 0; trial < 60; ++trial) {
    CollisionModel c = s.collision;
    ShapeSpec cap;
    cap.type = ShapeType::kCapsule;
    cap.radius = 0.03 + 0.02 * (u(rng) + 1.0);
    cap.length = 0.3 + 0.2 * u(rng);
    const Eigen::Quaterniond r = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
    const Eigen::Vector3d p(0.5 + 0.4 * u(rng), 0.12 * u(rng), 0.1 + 0.2 * u(rng));
    const Eigen::Isometry3d X_WO = pose(p, r);
    addObstacle(c, "capsule", cap, X_WO);
    const int pair = static_cast<int>(c.pairs.size()) - 2;  // link1 capsule vs obstacle
    ASSERT_EQ(c.bodies[c.pairs[pair].first].shape.type, ShapeType::kCapsule);
    Data d(s.model);
    CollisionData cd(s.model, c);
    PairDistance out;
    out.J_d = Eigen::RowVectorXd::Zero(s.model.nv);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
    forwardKinematics(s.model, d, q);
    updateGeometryPlacements(d, c, cd);
    computePairDistance(s.model, d, c, cd, pair, out);
    const Eigen::Vector3d a0(0.1, 0, 0.1), a1(0.9, 0, 0.1);
    const Eigen::Vector3d b0 = X_WO * Eigen::Vector3d(0, 0, -0.5 * cap.length),
                          b1 = X_WO * Eigen::Vector3d(0, 0, 0.5 * cap.length);
    const double expected = segmentDistance(a0, a1, b0, b1) - 0.05 - cap.radius;
    EXPECT_NEAR(out.distance, expected, 1e-12) << "trial " << trial;
    (expected > 0 ? apart : inside)++;
    checkDistanceJacobian(s.model, c, q, pair, 1e-6, "capsule trial " + std::to_string(trial));
  }
  EXPECT_GT(apart, 5);
  EXPECT_GT(inside, 2);
}

TEST(DistancePrimitives, JacobianNearContactAndPenetrating) {
  Scene s;
  ShapeSpec ball;
  ball.type = ShapeType::kSphere;
  ball.radius = 0.2;
  addObstacle(s.collision, "ball", ball, pose(Eigen::Vector3d(1.2, 0.35, 0.1), Eigen::Quaterniond::Identity()));
  const int pair = static_cast<int>(s.collision.pairs.size()) - 1;  // link2 sphere vs ball
  Data d(s.model);
  CollisionData cd(s.model, s.collision);
  PairDistance out;
  out.J_d = Eigen::RowVectorXd::Zero(s.model.nv);
  for (double target : {0.03, 1e-4, -0.01, -0.05}) {
    // Find q2 with the requested distance by bisection on the analytic distance.
    double lo = -1.5, hi = std::atan2(0.28, 0.16);  // hi: the centres coincide
    auto dist = [&](double q2) {
      Eigen::VectorXd q(3);
      q << 0.0, q2, 0.0;
      forwardKinematics(s.model, d, q);
      return ((d.X_WJ[1] * Eigen::Vector3d(0.4, 0, 0)) - Eigen::Vector3d(1.2, 0.35, 0.1)).norm() - 0.3;
    };
    ASSERT_GT(dist(lo), target);
    ASSERT_LT(dist(hi), target);
    for (int it = 0; it < 60; ++it) ((dist(0.5 * (lo + hi)) > target) ? lo : hi) = 0.5 * (lo + hi);
    Eigen::VectorXd q(3);
    q << 0.0, 0.5 * (lo + hi), 0.0;
    forwardKinematics(s.model, d, q);
    updateGeometryPlacements(d, s.collision, cd);
    computePairDistance(s.model, d, s.collision, cd, pair, out);
    EXPECT_NEAR(out.distance, target, 1e-9);
    checkDistanceJacobian(s.model, s.collision, q, pair, 1e-6, "sphere d=" + std::to_string(target));
  }
}

TEST(DistancePrimitives, MarginBroadPhaseAndDamperRow) {
  Scene s;
  ShapeSpec ball;
  ball.type = ShapeType::kSphere;
  ball.radius = 0.2;
  addObstacle(s.collision, "near", ball, pose(Eigen::Vector3d(1.4, 0.0, 0.1 + 0.32), Eigen::Quaterniond::Identity()));
  addObstacle(s.collision, "far", ball, pose(Eigen::Vector3d(5.0, 5.0, 5.0), Eigen::Quaterniond::Identity()));
  Data d(s.model);
  CollisionData cd(s.model, s.collision);
  forwardKinematics(s.model, d, Eigen::VectorXd::Zero(3));
  DistanceOptions opt;
  opt.margin = 0.05;
  const int n = computeDistances(s.model, d, s.collision, cd, opt);
  ASSERT_EQ(n, 1);  // link2 sphere (centre (1.4, 0, 0.1), r 0.1) vs "near": d = 0.32 - 0.3 = 0.02
  EXPECT_NEAR(cd.distances[0].distance, 0.02, 1e-6);
  EXPECT_LT(cd.num_narrow_phase, static_cast<int>(s.collision.pairs.size()));  // "far" rejected early
  DamperParams p;
  p.d_i = 0.05;
  p.d_s = 0.01;
  p.xi = 2.0;
  EXPECT_NEAR(damperLowerBound(cd.distances[0], p), -2.0 * (0.02 - 0.01) / 0.04, 1e-6);
  Eigen::MatrixXd A(4, s.model.nv);
  Eigen::VectorXd lb(4);
  ASSERT_EQ(fillDamperRows(cd, p, A, lb), 1);
  EXPECT_EQ(A.row(0), cd.distances[0].J_d);
  // Moving the link up (+z) is impossible for the planar arm; the slider moves another body.
  EXPECT_EQ(cd.distances[0].J_d[2], 0.0);
}

// A plate on link2 parallel to a wall (face against face): the closest points are not unique,
// the distance is only piecewise smooth, and its one-sided derivative along u is the minimum
// over the closest vertices. The single witness row J_d (one of GJK's closest points) gets it
// wrong in one of the two directions of joint2; the supporting-plane rows give it exactly
// (fillPlaneDamperRows: the cause of the paper scenario's 3 mm for d_s = 5 mm).
TEST(DistancePrimitives, PlaneDamperRowsBoundTheDistanceWhereWitnessesAreNotUnique) {
  Scene s;
  int joint2 = -1;
  for (size_t j = 0; j < s.model.joints.size(); ++j)
    if (s.model.joints[j].name == "joint2") joint2 = static_cast<int>(j);
  ASSERT_GE(joint2, 0);
  const int plate_id = addPlateAboveWall(s, 0.01);  // the wall's top face at y = -0.035
  int pair = -1;
  for (size_t k = 0; k < s.collision.pairs.size(); ++k)
    if (s.collision.pairs[k].first == plate_id) pair = static_cast<int>(k);
  ASSERT_GE(pair, 0);

  const Eigen::VectorXd q = Eigen::VectorXd::Zero(s.model.nq);
  Data d(s.model);
  CollisionData cd(s.model, s.collision);
  forwardKinematics(s.model, d, q);
  computeDistances(s.model, d, s.collision, cd, DistanceOptions{0.05});
  int k = -1;
  for (int i = 0; i < cd.num_active; ++i)
    if (cd.distances[static_cast<size_t>(i)].pair == pair) k = i;
  ASSERT_GE(k, 0);
  ASSERT_NEAR(cd.distances[static_cast<size_t>(k)].distance, 0.01, 1e-9);
  DamperParams p;  // d_i 0.05, d_s 0.005, xi 1
  Eigen::MatrixXd A(64, s.model.nv);
  Eigen::VectorXd lb(64);
  std::vector<PlaneRowInfo> info(64);
  const int rows = fillPlaneDamperRows(s.model, d, s.collision, cd, p, PlaneDamperOptions{}, A, lb, info.data());
  std::vector<int> mine;
  for (int r = 0; r < rows; ++r)
    if (info[static_cast<size_t>(r)].distance == k) mine.push_back(r);
  // Both closest features are faces; the wall's is the larger, so it carries the plane and the
  // rows are the plate's 4 bottom corners (within d_i of the wall's plane; the top ones are
  // 60 mm away). With the plate's plane the wall's far corners would make the rows conservative.
  ASSERT_EQ(mine.size(), 4u);
  for (int r : mine) {
    EXPECT_EQ(info[static_cast<size_t>(r)].guest, 1);
    EXPECT_NEAR(lb[r], -(0.01 - p.d_s) / (p.d_i - p.d_s), 1e-9);  // every corner is at d
  }

  // One-sided derivative of the distance along u by finite differences, vs min over the rows.
  auto derivative = [&](const Eigen::VectorXd& u) {
    const double eps = 1e-6;
    Data dd(s.model);
    CollisionData cc(s.model, s.collision);
    PairDistance out;
    out.J_d = Eigen::RowVectorXd::Zero(s.model.nv);
    Eigen::VectorXd qe(s.model.nq);
    integrate(s.model, q, u, eps, qe);
    forwardKinematics(s.model, dd, qe);
    updateGeometryPlacements(dd, s.collision, cc);
    computePairDistance(s.model, dd, s.collision, cc, pair, out);
    return (out.distance - 0.01) / eps;
  };
  double worst_witness = 0;
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 12; ++trial) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(s.model.nv);
    if (trial < 2) u[s.model.joints[static_cast<size_t>(joint2)].idx_v] = trial == 0 ? 1.0 : -1.0;
    else
      for (int i = 0; i < s.model.nv; ++i) u[i] = normal(rng);
    double rows_min = 1e300;
    for (int r : mine) rows_min = std::min(rows_min, A.row(r).dot(u));
    const double fd = derivative(u);
    EXPECT_NEAR(rows_min, fd, 1e-4 * (1.0 + u.norm())) << "trial " << trial;
    worst_witness = std::max(worst_witness, cd.distances[static_cast<size_t>(k)].J_d.dot(u) - fd);
  }
  // joint2 turns the plate about z at x = 1: its corners at x = 1.25 and 1.55 move at 0.25 and
  // 0.55 m/rad along y; any single witness point over-estimates one of the two directions.
  EXPECT_GT(worst_witness, 0.05);
}

// The inclusion distance d_inc (DamperParams::d_inc >= d_i; docs/components.md "collision"): a
// pair between d_i and d_inc gets the damper row of the same formula (its allowed approach speed
// xi (d - d_s) / (d_i - d_s) > xi: looser, still a damper), a pair beyond d_inc gets none, and
// d_inc = 0 (the default) keeps the rows of the pairs within d_i alone.
TEST(DistancePrimitives, InclusionDistanceGivesLooserRowsUpToItAndNoneBeyond) {
  Scene s;
  ShapeSpec ball;
  ball.type = ShapeType::kSphere;
  ball.radius = 0.2;
  // link2's sphere: centre (1.4, 0, 0.1), radius 0.1 at q = 0.
  addObstacle(s.collision, "between", ball, pose(Eigen::Vector3d(1.4, 0.0, 0.1 + 0.3 + 0.08), Eigen::Quaterniond::Identity()));
  addObstacle(s.collision, "beyond", ball, pose(Eigen::Vector3d(1.4, 0.3 + 0.15, 0.1), Eigen::Quaterniond::Identity()));
  Data d(s.model);
  CollisionData cd(s.model, s.collision);
  forwardKinematics(s.model, d, Eigen::VectorXd::Zero(3));
  computeDistances(s.model, d, s.collision, cd, DistanceOptions{0.2});  // both obstacles' pairs
  // Rows of fillDamperRows / fillPlaneDamperRows with an obstacle (name -> lower bounds).
  auto rows = [&](const DamperParams& p, bool plane) {
    Eigen::MatrixXd A(64, s.model.nv);
    Eigen::VectorXd lb(64);
    std::vector<PlaneRowInfo> info(64);
    const int n = plane ? fillPlaneDamperRows(s.model, d, s.collision, cd, p, PlaneDamperOptions{}, A, lb, info.data())
                        : fillDamperRows(cd, p, A, lb, info.data());
    std::map<std::string, std::vector<double>> out;
    for (int r = 0; r < n; ++r) {
      const PairDistance& pd = cd.distances[static_cast<size_t>(info[static_cast<size_t>(r)].distance)];
      const CollisionPair& pair = s.collision.pairs[static_cast<size_t>(pd.pair)];
      for (const int b : {pair.first, pair.second}) {
        const std::string& name = s.collision.bodies[static_cast<size_t>(b)].name;
        if (name != "between" && name != "beyond") continue;
        out[name].push_back(lb[r]);
        EXPECT_EQ(A.row(r), pd.J_d) << name << ": a round pair's row is its J_d";
      }
    }
    return out;
  };
  DamperParams p;
  p.d_i = 0.05;
  p.d_s = 0.005;
  p.xi = 1.0;
  EXPECT_EQ(p.inclusion(), 0.05) << "d_inc 0: d_i";
  EXPECT_TRUE(rows(p, false).empty()) << "both pairs are beyond d_i";
  p.d_inc = 0.1;
  EXPECT_EQ(p.inclusion(), 0.1);
  for (const bool plane : {false, true}) {
    SCOPED_TRACE(plane ? "plane rows" : "witness rows");
    const auto got = rows(p, plane);
    ASSERT_EQ(got.count("between"), 1u) << "no row for the pair 80 mm apart";
    ASSERT_EQ(got.at("between").size(), 1u);
    const double lb = got.at("between")[0];
    EXPECT_NEAR(lb, -1.0 * (0.08 - 0.005) / (0.05 - 0.005), 1e-6);
    EXPECT_LT(lb, -p.xi) << "looser than any row within d_i";
    EXPECT_EQ(got.count("beyond"), 0u) << "a row for the pair 150 mm apart (d_inc 100 mm)";
  }
}

// Plane rows with an inclusion distance: the guest vertices up to d_inc from the host's plane
// get rows (a plate 10 mm above a parallel wall: its 4 bottom corners at 10 mm, its 4 top ones
// at 60 mm, beyond d_i), and a plate 80 mm above the wall (between d_i and d_inc) gets the rows of
// its bottom corners, none of its top ones (130 mm).
TEST(DistancePrimitives, InclusionDistanceTakesThePlaneRowsOfVerticesUpToIt) {
  auto plate_rows = [](double gap, const DamperParams& p) {
    Scene s;
    const int plate_id = addPlateAboveWall(s, gap);
    Data d(s.model);
    CollisionData cd(s.model, s.collision);
    forwardKinematics(s.model, d, Eigen::VectorXd::Zero(s.model.nq));
    computeDistances(s.model, d, s.collision, cd, DistanceOptions{p.inclusion()});
    Eigen::MatrixXd A(64, s.model.nv);
    Eigen::VectorXd lb(64);
    std::vector<PlaneRowInfo> info(64);
    PlaneDamperOptions options;
    options.max_rows_per_pair = 8;
    const int n = fillPlaneDamperRows(s.model, d, s.collision, cd, p, options, A, lb, info.data());
    std::vector<double> gaps;  // of the plate's rows, from their bounds
    for (int r = 0; r < n; ++r) {
      const PlaneRowInfo& in = info[static_cast<size_t>(r)];
      if (s.collision.pairs[static_cast<size_t>(cd.distances[static_cast<size_t>(in.distance)].pair)].first != plate_id) continue;
      EXPECT_EQ(in.guest, 1) << "the wall's face is the larger: it carries the plane";
      gaps.push_back(p.d_s - lb[r] * (p.d_i - p.d_s) / p.xi);
    }
    std::sort(gaps.begin(), gaps.end());
    return gaps;
  };
  DamperParams p;  // d_i 0.05, d_s 0.005, xi 1
  auto near = [](const std::vector<double>& gaps, std::vector<double> want) {
    if (gaps.size() != want.size()) return false;
    for (size_t i = 0; i < want.size(); ++i)
      if (std::abs(gaps[i] - want[i]) > 1e-9) return false;
    return true;
  };
  std::vector<double> g = plate_rows(0.01, p);
  EXPECT_TRUE(near(g, {0.01, 0.01, 0.01, 0.01})) << "d_inc 0: the bottom corners only; " << ::testing::PrintToString(g);
  p.d_inc = 0.1;
  g = plate_rows(0.01, p);
  EXPECT_TRUE(near(g, {0.01, 0.01, 0.01, 0.01, 0.06, 0.06, 0.06, 0.06})) << ::testing::PrintToString(g);
  g = plate_rows(0.08, p);
  EXPECT_TRUE(near(g, {0.08, 0.08, 0.08, 0.08})) << "80 mm: the bottom corners; " << ::testing::PrintToString(g);
  p.d_inc = 0.0;
  EXPECT_TRUE(plate_rows(0.08, p).empty()) << "80 mm with d_inc 0: beyond d_i, no row";
}
