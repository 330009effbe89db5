// World obstacles read from a JSON file (tests/geometry/data/obstacles.json): every shape type,
// poses with rpy, a mirrored mesh relative to the file, distances against hand-computed values
// on the planar arm at q = 0, and errors that name the file and the obstacle.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/distance.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "robots.hpp"

using namespace hqp::geometry;

namespace {

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

int pairOf(const CollisionModel& c, const std::string& a, const std::string& b) {
  const int ia = c.bodyId(a), ib = c.bodyId(b);
  for (size_t k = 0; k < c.pairs.size(); ++k)
    if ((c.pairs[k].first == ia && c.pairs[k].second == ib) || (c.pairs[k].first == ib && c.pairs[k].second == ia))
      return static_cast<int>(k);
  return -1;
}

}  // namespace

TEST(Obstacles, LoadedFromJsonFile) {
  const std::string urdf = test::dataDir() + "/planar_2link.urdf";
  const Model m = loadModel(urdf);
  CollisionModel c = loadCollisionModel(m, urdf);
  const size_t robot_bodies = c.bodies.size(), self_pairs = c.pairs.size();
  ASSERT_EQ(robot_bodies, 2u);  // link1 (capsule: cylinder + 2 spheres merged), link2 (sphere)
  EXPECT_EQ(loadObstacles(c, test::dataDir() + "/obstacles.json"), 5);
  ASSERT_EQ(c.bodies.size(), robot_bodies + 5);
  EXPECT_EQ(c.pairs.size(), self_pairs + 5 * robot_bodies);  // each obstacle against each robot body

  const CollisionBody& table = c.bodies[c.bodyId("table")];
  EXPECT_TRUE(table.obstacle);
  EXPECT_EQ(table.joint, -1);
  EXPECT_EQ(table.shape.type, ShapeType::kBox);
  EXPECT_TRUE(table.shape.box_size.isApprox(Eigen::Vector3d(2.0, 1.0, 0.1)));
  EXPECT_TRUE(table.X_JG.translation().isApprox(Eigen::Vector3d(0.5, 0.0, -0.2)));
  EXPECT_TRUE((table.X_JG.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));  // yaw 90 deg
  EXPECT_EQ(c.bodies[c.bodyId("ball")].shape.type, ShapeType::kSphere);
  EXPECT_EQ(c.bodies[c.bodyId("post")].shape.type, ShapeType::kCylinder);
  EXPECT_EQ(c.bodies[c.bodyId("rail")].shape.type, ShapeType::kCapsule);
  const CollisionBody& cube = c.bodies[c.bodyId("obstacle_4")];  // unnamed: obstacle_<index>
  EXPECT_EQ(cube.shape.type, ShapeType::kConvex);
  EXPECT_EQ(cube.hull_vertices, 8);
  EXPECT_NE(cube.shape.mesh_file.find("cube_10cm.stl"), std::string::npos);
  for (const auto& v : cube.hull_graph->vertices) EXPECT_LE(v.y(), 1e-12);  // scale y = -1 mirrors

  Data d(m);
  forwardKinematics(m, d, Eigen::VectorXd::Zero(m.nq));
  CollisionData cd(m, c);
  updateGeometryPlacements(d, c, cd);
  // link1: capsule r 0.05 along x from 0.1 to 0.9 at z 0.1; link2: sphere r 0.1 at (1.4, 0, 0.1).
  struct Expected {
    const char *body, *obstacle;
    double d, tol;  // closed forms are exact; GJK (box, cylinder, mesh) to ~1e-6 m
  };
  const Expected expected[] = {
      {"link1", "table", 0.2, 1e-6},                                 // top at z -0.15
      {"link2", "table", std::hypot(0.4, 0.25) - 0.1, 1e-6},         // edge x = 1 (yawed footprint)
      {"link2", "ball", 0.25 - 0.15, 1e-12},
      {"link1", "ball", std::hypot(0.5, 0.25) - 0.1, 1e-12},
      {"link1", "post", 0.25 - 0.05, 1e-6},                          // post along y from 0.25
      {"link1", "rail", 0.3 - 0.05 - 0.03, 1e-12},
      {"link2", "rail", std::hypot(0.7, 0.3) - 0.13, 1e-12},
      {"link2", "obstacle_4", 0.3 - 0.1, 1e-6},                      // mirrored cube y in [-0.4, -0.3]
  };
  PairDistance out;
  out.J_d = Eigen::RowVectorXd::Zero(m.nv);
  for (const Expected& e : expected) {
    const int p = pairOf(c, e.body, e.obstacle);
    ASSERT_GE(p, 0) << e.body << " - " << e.obstacle;
    computePairDistance(m, d, c, cd, p, out);
    EXPECT_NEAR(out.distance, e.d, e.tol) << e.body << " - " << e.obstacle;
    EXPECT_NEAR((out.p_W1 - out.p_W2).norm(), e.d, e.tol) << e.body << " - " << e.obstacle;
  }
  // Within a 0.15 m margin only ball - link2 (0.10) remains.
  DistanceOptions opt;
  opt.margin = 0.15;
  ASSERT_EQ(computeDistances(m, d, c, cd, opt), 1);
  EXPECT_EQ(cd.distances[0].pair, pairOf(c, "link2", "ball"));
}

TEST(Obstacles, BadFilesNameTheFileAndObstacle) {
  const std::string urdf = test::dataDir() + "/planar_2link.urdf";
  const Model m = loadModel(urdf);
  CollisionModel c = loadCollisionModel(m, urdf);
  std::string msg = messageOf([&] { loadObstacles(c, "/nonexistent/obstacles.json"); });
  EXPECT_NE(msg.find("/nonexistent/obstacles.json"), std::string::npos) << msg;
  msg = messageOf([&] { loadObstacles(c, test::dataDir() + "/obstacles_bad_type.json"); });
  EXPECT_NE(msg.find("obstacles_bad_type.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'blob'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("torus"), std::string::npos) << msg;
  msg = messageOf([&] { loadObstacles(c, test::dataDir() + "/obstacles_missing_mesh.json"); });
  EXPECT_NE(msg.find("obstacles_missing_mesh.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no_such_mesh.stl"), std::string::npos) << msg;
  msg = messageOf([&] { loadObstacles(c, test::dataDir() + "/planar_2link.urdf"); });  // not JSON
  EXPECT_NE(msg.find("planar_2link.urdf"), std::string::npos) << msg;
  // A degenerate shape names its obstacle (the shape's message alone did not say which).
  const std::string flat = ::testing::TempDir() + "/obstacles_flat_box.json";
  std::ofstream(flat) << R"({"obstacles": [{"name": "ball", "type": "sphere", "radius": 0.1},
                                           {"name": "flat", "type": "box", "size": [1, 0, 1]}]})";
  CollisionModel c2 = loadCollisionModel(m, urdf);
  msg = messageOf([&] { loadObstacles(c2, flat); });
  EXPECT_NE(msg.find("obstacles_flat_box.json': obstacle 1 ('flat'): box with a non-positive side"), std::string::npos)
      << msg;
  EXPECT_EQ(c.bodies.size(), 2u);  // nothing added by the failures
}
