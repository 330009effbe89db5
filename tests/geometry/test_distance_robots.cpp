// Distance Jacobians by finite differences on every shipped robot (convex hulls of the meshes,
// boxes, cylinders, capsules), at random configurations, including near-contact and penetrating
// pairs when the draws produce them.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/distance.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "hqp/geometry/srdf.hpp"
#include "robots.hpp"

using namespace hqp::geometry;

TEST(DistanceRobots, JacobiansMatchFiniteDifferences) {
  int checked = 0, penetrating = 0, near_contact = 0;
  for (const auto& files : test::shippedRobots()) {
    ModelOptions o;
    o.free_flyer = files.free_flyer;
    const Model m = loadModel(files.urdf, o);
    CollisionModel c = loadCollisionModel(m, files.urdf);
    removeDisabledPairs(m, c, loadSrdf(files.srdf));
    Data d(m);
    CollisionData cd(m, c);
    PairDistance plus, minus;
    plus.J_d = minus.J_d = Eigen::RowVectorXd::Zero(m.nv);
    DistanceOptions opt;
    opt.margin = 0.05;
    for (unsigned seed = 1; seed <= 4; ++seed) {
      const Eigen::VectorXd q = randomConfiguration(m, 100 + seed);
      forwardKinematics(m, d, q);
      const int n = computeDistances(m, d, c, cd, opt);
      std::vector<PairDistance> active(cd.distances.begin(), cd.distances.begin() + n);
      for (const PairDistance& at : active) {
        if (std::abs(at.distance) < 1e-4) ++near_contact;
        if (at.distance < 0) ++penetrating;
        const double eps = 1e-4;  // GJK/EPA results are accurate to ~1e-8 m
        double worst = 0.0;
        for (int i = 0; i < m.nv; ++i) {
          forwardKinematics(m, d, test::perturb(m, q, i, eps));
          updateGeometryPlacements(d, c, cd);
          computePairDistance(m, d, c, cd, at.pair, plus);
          forwardKinematics(m, d, test::perturb(m, q, i, -eps));
          updateGeometryPlacements(d, c, cd);
          computePairDistance(m, d, c, cd, at.pair, minus);
          worst = std::max(worst, std::abs(at.J_d[i] - (plus.distance - minus.distance) / (2 * eps)));
        }
        const auto& pair = c.pairs[at.pair];
        EXPECT_LT(worst, 5e-3 * std::max(1.0, at.J_d.cwiseAbs().maxCoeff()))
            << files.name << " " << c.bodies[pair.first].name << " - " << c.bodies[pair.second].name
            << " d = " << at.distance;
        ++checked;
      }
    }
  }
  std::cout << "checked " << checked << " pairs, " << penetrating << " penetrating, " << near_contact
            << " near contact\n";
  EXPECT_GT(checked, 20);
  EXPECT_GT(penetrating, 0);
}

namespace {
struct Loaded {
  Model m;
  CollisionModel c;
};
Loaded loadRobot(const test::RobotFiles& files, double hull_tolerance) {
  ModelOptions o;
  o.free_flyer = files.free_flyer;
  Loaded r{loadModel(files.urdf, o), {}};
  CollisionOptions co;
  co.hull_tolerance = hull_tolerance;
  r.c = loadCollisionModel(r.m, files.urdf, co);
  removeDisabledPairs(r.m, r.c, loadSrdf(files.srdf));
  return r;
}
/// One shipped robot ready for distance queries: model, collision model, their data, and one
/// PairDistance with its J_d sized.
struct Scene {
  explicit Scene(const test::RobotFiles& files)
      : r(loadRobot(files, kDefaultHullTolerance)), d(r.m), cd(r.m, r.c) {
    a.J_d = Eigen::RowVectorXd::Zero(r.m.nv);
  }
  Loaded r;
  Data d;
  CollisionData cd;
  PairDistance a;
};
}  // namespace

// The broad phase (bounding spheres, then oriented boxes) never drops a pair within the margin:
// the active set equals the brute-force one (every pair through the narrow phase).
TEST(DistanceRobots, BroadPhaseKeepsEveryPairWithinTheMargin) {
  for (const auto& files : test::shippedRobots()) {
    Scene scene(files);
    auto& [r, d, cd, out] = scene;
    for (double margin : {0.0, 0.02, 0.05, 0.2}) {
      DistanceOptions opt;
      opt.margin = margin;
      int rejected = 0;
      for (unsigned seed = 1; seed <= 6; ++seed) {
        forwardKinematics(r.m, d, randomConfiguration(r.m, 300 + seed));
        const int n = computeDistances(r.m, d, r.c, cd, opt);
        std::vector<int> active;
        for (int k = 0; k < n; ++k) active.push_back(cd.distances[k].pair);
        std::vector<int> brute;
        for (int p = 0; p < static_cast<int>(r.c.pairs.size()); ++p) {
          computePairDistance(r.m, d, r.c, cd, p, out);
          if (out.distance <= margin) brute.push_back(p);
          rejected += !passesBroadPhase(r.c, cd, p, margin);
        }
        EXPECT_EQ(active, brute) << files.name << " margin " << margin << " seed " << seed;
      }
      if (margin <= 0.05) {
        EXPECT_GT(rejected, 0) << files.name;
      }
    }
  }
}

// Our GJK/EPA entry (FCL's libccd routine with hill-climbing support functions) gives FCL's
// fcl::distance() result, except where our check of libccd's answer replaced it by the certified
// GJK's: that one is smaller (see SeparationDistanceIsBoundedByVerticesAndPlane).
TEST(DistanceRobots, NarrowPhaseMatchesFclDistance) {
  int checked = 0, penetrating = 0;
  for (const auto& files : test::shippedRobots()) {
    const Loaded r = loadRobot(files, kDefaultHullTolerance);
    Data d(r.m);
    CollisionData ours(r.m, r.c), fcl_cd(r.m, r.c);
    fcl_cd.use_fcl_distance = true;
    PairDistance a, b;
    a.J_d = b.J_d = Eigen::RowVectorXd::Zero(r.m.nv);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      forwardKinematics(r.m, d, randomConfiguration(r.m, 400 + seed));
      updateGeometryPlacements(d, r.c, ours);
      updateGeometryPlacements(d, r.c, fcl_cd);
      for (int p = 0; p < static_cast<int>(r.c.pairs.size()); ++p) {
        if (!passesBroadPhase(r.c, ours, p, 0.05)) continue;
        const int recomputed = ours.num_recomputed;
        computePairDistance(r.m, d, r.c, ours, p, a);
        computePairDistance(r.m, d, r.c, fcl_cd, p, b);
        const auto& pair = r.c.pairs[p];
        const std::string where = files.name + " " + r.c.bodies[pair.first].name + " - " + r.c.bodies[pair.second].name;
        if (ours.num_recomputed == recomputed) EXPECT_NEAR(a.distance, b.distance, 1e-6) << where;
        else EXPECT_LT(a.distance, b.distance) << where;
        if (std::abs(a.distance - b.distance) < 1e-6 && a.distance > 1e-4) {  // unique witnesses when apart
          EXPECT_LT((a.p_W1 - a.p_W2).norm() - a.distance, 1e-6) << where;
        }
        penetrating += a.distance < 0;
        ++checked;
      }
    }
  }
  std::cout << "checked " << checked << " pairs, " << penetrating << " penetrating\n";
  EXPECT_GT(checked, 100);
  EXPECT_GT(penetrating, 0);
}

namespace {
/// Vertices of a polytope body in W (hulls and boxes; empty for round shapes).
std::vector<Eigen::Vector3d> verticesW(const CollisionBody& b, const Eigen::Isometry3d& X_WG) {
  std::vector<Eigen::Vector3d> v;
  if (b.shape.type == ShapeType::kConvex && b.hull_graph)
    for (const auto& x : b.hull_graph->vertices) v.push_back(X_WG * x);
  if (b.shape.type == ShapeType::kBox)
    for (int i = 0; i < 8; ++i)
      v.push_back(X_WG * Eigen::Vector3d((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5)
                             .cwiseProduct(b.shape.box_size));
  return v;
}
}  // namespace

// The separation distance of two polytopes is checked by bounds that do not trust GJK: it is
// at most the smallest vertex-to-vertex distance, and at least the separating-plane bound along
// the returned normal (min over body 1's vertices of n.x minus max over body 2's of n.y), touching
// pairs (|d| <= 1 um) included. libccd's
// GJK (behind fcl::distance too) breaks the upper bound at TALOS's half_sitting: 67.8 mm for
// leg_left_5_link | leg_right_5_link, two of whose hull vertices are 46.6 mm apart; the
// certified GJK replaces such answers (geometry/src/gjk_distance.hpp).
TEST(DistanceRobots, SeparationDistanceIsBoundedByVerticesAndPlane) {
  int checked = 0;
  for (const auto& files : test::shippedRobots()) {
    Scene scene(files);
    auto& [r, d, cd, a] = scene;
    const Srdf srdf = loadSrdf(files.srdf);
    std::vector<Eigen::VectorXd> postures;
    if (files.name == "talos") postures.push_back(groupStateConfiguration(r.m, srdf, "half_sitting"));
    // iCub with its free-flyer at seed 457: libccd puts r_lower_leg - r_ankle_1 "0.1 um apart"
    // (plane bound along its normal -0.24 m); they overlap by 36 mm.
    if (files.name == "icub") postures.push_back(randomConfiguration(r.m, 457));
    for (unsigned seed = 1; seed <= 40; ++seed) postures.push_back(randomConfiguration(r.m, 900 + seed));
    for (const Eigen::VectorXd& q : postures) {
      forwardKinematics(r.m, d, q);
      updateGeometryPlacements(d, r.c, cd);
      for (int p = 0; p < static_cast<int>(r.c.pairs.size()); ++p) {
        if (!passesBroadPhase(r.c, cd, p, 0.1)) continue;
        const auto& pair = r.c.pairs[p];
        const std::vector<Eigen::Vector3d> v1 = verticesW(r.c.bodies[pair.first], cd.X_WG[pair.first]);
        const std::vector<Eigen::Vector3d> v2 = verticesW(r.c.bodies[pair.second], cd.X_WG[pair.second]);
        if (v1.empty() || v2.empty()) continue;
        computePairDistance(r.m, d, r.c, cd, p, a);
        if (a.distance < -1e-6) continue;  // penetrating: PenetrationDepthIsTheSmallestOverlap
        const std::string where = files.name + " " + r.c.bodies[pair.first].name + " - " + r.c.bodies[pair.second].name;
        double vertex_min = std::numeric_limits<double>::infinity();
        double low1 = std::numeric_limits<double>::infinity(), high2 = -low1;
        for (const auto& x : v1) {
          low1 = std::min(low1, a.n_W.dot(x));
          for (const auto& y : v2) vertex_min = std::min(vertex_min, (x - y).norm());
        }
        for (const auto& y : v2) high2 = std::max(high2, a.n_W.dot(y));
        EXPECT_LE(a.distance, vertex_min + 2e-6) << where;  // CollisionData::certify_tolerance 1e-6
        EXPECT_GE(low1 - high2, a.distance - 2e-6) << where;
        if (a.distance > 1e-6) {
          EXPECT_NEAR((a.p_W1 - a.p_W2).norm(), a.distance, 1e-9) << where;
        }
        ++checked;
      }
    }
  }
  std::cout << "checked " << checked << " separated polytope pairs\n";
  EXPECT_GT(checked, 1000);
}

// Penetration depths (our EPA, geometry/src/epa_penetration.hpp) checked against the overlap
// of the two polytopes along a direction (max over body 2's vertices of m.y minus min over body
// 1's of m.x: how far body 1 must move along m): along the returned normal it equals the depth,
// and along 200 other directions it is never smaller. Panda's primitive model with a free-flyer
// at randomConfiguration(1147) aborted the process in libccd's EPA (panda_link2 - panda_hand_0,
// an assertion that Debian's libfcl keeps): every pair there is computed too.
TEST(DistanceRobots, PenetrationDepthIsTheSmallestOverlap) {
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss;
  std::vector<Eigen::Vector3d> dirs(200);
  for (auto& m : dirs) m = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
  int checked = 0, computed_1147 = 0;
  std::vector<test::RobotFiles> robots = test::shippedRobots();
  for (const auto& files : test::shippedRobots()) {
    if (files.name != "panda_collision") continue;
    robots.push_back(files);
    robots.back().name = "panda_collision_ff";
    robots.back().free_flyer = true;
  }
  for (const auto& files : robots) {
    Scene scene(files);
    auto& [r, d, cd, a] = scene;
    std::vector<unsigned> seeds;
    for (unsigned seed = 1; seed <= 40; ++seed) seeds.push_back(1000 + seed);
    if (files.name == "panda_collision_ff") seeds = {1147};
    for (unsigned seed : seeds) {
      forwardKinematics(r.m, d, randomConfiguration(r.m, seed));
      updateGeometryPlacements(d, r.c, cd);
      for (int p = 0; p < static_cast<int>(r.c.pairs.size()); ++p) {
        if (!passesBroadPhase(r.c, cd, p, 0.0)) continue;
        computePairDistance(r.m, d, r.c, cd, p, a);
        computed_1147 += seed == 1147;
        if (a.distance >= -1e-6) continue;
        const auto& pair = r.c.pairs[p];
        const std::vector<Eigen::Vector3d> v1 = verticesW(r.c.bodies[pair.first], cd.X_WG[pair.first]);
        const std::vector<Eigen::Vector3d> v2 = verticesW(r.c.bodies[pair.second], cd.X_WG[pair.second]);
        if (v1.empty() || v2.empty()) continue;
        auto overlap = [&](const Eigen::Vector3d& m) {
          double low1 = std::numeric_limits<double>::infinity(), high2 = -low1;
          for (const auto& x : v1) low1 = std::min(low1, m.dot(x));
          for (const auto& y : v2) high2 = std::max(high2, m.dot(y));
          return high2 - low1;
        };
        const std::string where = files.name + " seed " + std::to_string(seed) + " " +
                                  r.c.bodies[pair.first].name + " - " + r.c.bodies[pair.second].name;
        const double depth = -a.distance;
        EXPECT_NEAR(overlap(a.n_W), depth, 2e-6) << where;
        double smallest = std::numeric_limits<double>::infinity();
        for (const auto& m : dirs) smallest = std::min(smallest, overlap(m));
        EXPECT_LE(depth, smallest + 2e-6) << where;
        ++checked;
      }
    }
  }
  std::cout << "checked " << checked << " penetrating polytope pairs; " << computed_1147
            << " pairs computed at Panda primitives' seed 1147\n";
  EXPECT_GT(checked, 100);
  EXPECT_GT(computed_1147, 0);
}

// Simplified hulls contain the exact ones: their distance is never larger, and smaller by at
// most the two inflations (TALOS, all pairs past the broad phase).
TEST(DistanceRobots, SimplifiedHullsUnderestimateByAtMostTheInflation) {
  const auto robots = test::shippedRobots();
  const Loaded exact = loadRobot(robots[0], 0.0), simple = loadRobot(robots[0], kDefaultHullTolerance);
  ASSERT_EQ(exact.c.pairs.size(), simple.c.pairs.size());
  Data d(exact.m);
  CollisionData ce(exact.m, exact.c), cs(simple.m, simple.c);
  PairDistance a, b;
  a.J_d = b.J_d = Eigen::RowVectorXd::Zero(exact.m.nv);
  int checked = 0;
  double worst = 0.0;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    forwardKinematics(exact.m, d, randomConfiguration(exact.m, 500 + seed));
    updateGeometryPlacements(d, exact.c, ce);
    updateGeometryPlacements(d, simple.c, cs);
    for (int p = 0; p < static_cast<int>(exact.c.pairs.size()); ++p) {
      if (!passesBroadPhase(exact.c, ce, p, 0.05)) continue;
      computePairDistance(exact.m, d, exact.c, ce, p, a);
      computePairDistance(simple.m, d, simple.c, cs, p, b);
      const auto& pair = simple.c.pairs[p];
      const double bound = simple.c.bodies[pair.first].hull_inflation + simple.c.bodies[pair.second].hull_inflation;
      EXPECT_LE(b.distance, a.distance + 1e-7) << p;
      EXPECT_LE(a.distance - b.distance, bound + 1e-7) << p;
      worst = std::max(worst, a.distance - b.distance);
      ++checked;
    }
  }
  std::cout << "checked " << checked << " pairs, largest underestimate " << worst * 1e3 << " mm\n";
  EXPECT_GT(checked, 50);
}

// walkHullUpwards (hull_walk.hpp, used by the plane damper rows) visits a hull's vertices in
// increasing order of m.v from any start: on every hull of every shipped robot, for random
// directions and starts, the first k values it visits are the k smallest of a full scan, and a
// walk stopped at a level visits exactly the vertices below it.
TEST(DistanceRobots, HullWalkVisitsVerticesInIncreasingOrder) {
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss;
  int hulls = 0, walks = 0;
  for (const auto& files : test::shippedRobots()) {
    Scene scene(files);
    HullWalk walk;
    for (const CollisionBody& b : scene.r.c.bodies) {
      if (b.shape.type != ShapeType::kConvex || !b.hull_graph) continue;
      const HullGraph& g = *b.hull_graph;
      const int nv = static_cast<int>(g.vertices.size());
      walk.reserve(g.vertices.size());
      ++hulls;
      for (int t = 0; t < 20; ++t) {
        const Eigen::Vector3d m = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
        std::vector<double> all;
        for (const auto& v : g.vertices) all.push_back(m.dot(v));
        std::sort(all.begin(), all.end());
        const int start = std::uniform_int_distribution<int>(0, nv - 1)(rng);
        const std::string where = files.name + " " + b.name + " walk " + std::to_string(t);
        // Every vertex, in order.
        std::vector<double> seen;
        std::vector<char> visited(nv, 0);
        const int low = walkHullUpwards(g, m, start, walk, [&](int i, double value) {
          EXPECT_FALSE(visited[i]) << where;
          visited[i] = 1;
          EXPECT_DOUBLE_EQ(value, m.dot(g.vertices[i])) << where;
          seen.push_back(value);
          return true;
        });
        ASSERT_EQ(static_cast<int>(seen.size()), nv) << where;
        EXPECT_EQ(m.dot(g.vertices[low]), all.front()) << where;
        for (int i = 0; i < nv; ++i) ASSERT_EQ(seen[i], all[i]) << where << " position " << i;
        // Stopped at a level 5 mm above the lowest: the same vertices as the scan below it.
        const double level = all.front() + 0.005;
        int below = 0;
        walkHullUpwards(g, m, start, walk, [&](int, double value) {
          if (value > level) return false;
          ++below;
          return true;
        });
        EXPECT_EQ(below, static_cast<int>(std::upper_bound(all.begin(), all.end(), level) - all.begin())) << where;
        ++walks;
      }
    }
  }
  std::cout << "checked " << walks << " walks on " << hulls << " hulls\n";
  EXPECT_GT(hulls, 20);
}
