// SRDF filtering, collision bodies of the shipped robots, mirrored meshes, iCub up-axis.
#include <gtest/gtest.h>

#include <fstream>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/convex_hull.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "hqp/geometry/mesh.hpp"
#include "hqp/geometry/srdf.hpp"
#include "robots.hpp"

using namespace hqp::geometry;

TEST(Srdf, TalosEnabledPairs) {
  const std::string dir = test::robotsDir() + "/talos/";
  const Model m = loadModel(dir + "talos_reduced.urdf", {true});
  CollisionModel c = loadCollisionModel(m, dir + "talos_reduced.urdf");
  EXPECT_EQ(c.collisionLinks().size(), 52u);
  EXPECT_EQ(c.bodies.size(), 52u);
  EXPECT_EQ(c.pairs.size(), 1326u);
  const Srdf srdf = loadSrdf(dir + "talos.srdf");
  EXPECT_EQ(srdf.disabled_pairs.size(), 459u);
  EXPECT_EQ(removeDisabledPairs(m, c, srdf), 433);
  EXPECT_EQ(c.pairs.size(), 893u);
  int mirrored = 0, meshes = 0, cylinders = 0, boxes = 0;
  for (const auto& b : c.bodies) {
    meshes += b.shape.type == ShapeType::kConvex;
    cylinders += b.shape.type == ShapeType::kCylinder;
    boxes += b.shape.type == ShapeType::kBox;
    mirrored += b.shape.scale.prod() < 0;
  }
  EXPECT_EQ(meshes, 47);
  EXPECT_EQ(cylinders, 4);
  EXPECT_EQ(boxes, 1);
  EXPECT_EQ(mirrored, 13);
}

TEST(Srdf, GroupStates) {
  const std::string dir = test::robotsDir() + "/talos/";
  const Model m = loadModel(dir + "talos_reduced.urdf", {true});
  const Srdf srdf = loadSrdf(dir + "talos.srdf");
  const Eigen::VectorXd q = groupStateConfiguration(m, srdf, "half_sitting");
  ASSERT_EQ(q.size(), m.nq);
  EXPECT_NEAR(q.segment<4>(3).norm(), 1.0, 1e-12);
  EXPECT_NE(q[m.joints[m.jointId("leg_left_4_joint")].idx_q], 0.0);  // knees bent
  EXPECT_THROW(groupStateConfiguration(m, srdf, "no_such_state"), std::out_of_range);
  const Model fixed = loadModel(dir + "talos_reduced.urdf");  // no free-flyer: root_joint ignored
  EXPECT_EQ(groupStateConfiguration(fixed, srdf, "half_sitting").size(), fixed.nq);
  // A value that is not a number: "1.5abc" was read as 1.5, "abc" as no value.
  for (const char* bad : {"1.5abc", "abc", "0.1 nan"}) {
    const std::string path = ::testing::TempDir() + "/bad_value.srdf";
    std::ofstream(path) << "<robot name='talos'><group_state name='s' group='g'><joint name='leg_left_4_joint' value='"
                        << bad << "'/></group_state></robot>";
    std::string message;
    try {
      loadSrdf(path);
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    EXPECT_NE(message.find("group_state 's' joint 'leg_left_4_joint': value '" + std::string(bad) +
                           "' is not a list of numbers (line 1)"),
              std::string::npos)
        << bad << ": " << message;
  }
}

TEST(Srdf, PandaPairsAndCapsules) {
  const std::string dir = test::robotsDir() + "/panda/";
  const Model m = loadModel(dir + "panda_collision.urdf");
  CollisionModel c = loadCollisionModel(m, dir + "panda_collision.urdf");
  int capsules = 0;
  for (const auto& b : c.bodies) capsules += b.shape.type == ShapeType::kCapsule;
  EXPECT_GT(capsules, 5);
  const size_t before = c.pairs.size();
  EXPECT_GT(removeDisabledPairs(m, c, loadSrdf(dir + "panda.srdf")), 0);
  EXPECT_LT(c.pairs.size(), before);
}

// Another robot's SRDF (Panda's with TALOS) removed no pair before: TALOS's adjacent links, in
// contact by design, all became collision rows. Refused, naming the file, a link and the robot.
TEST(Srdf, AnotherRobotsSrdfIsRefused) {
  const std::string talos = test::robotsDir() + "/talos/talos_reduced.urdf";
  const std::string panda_srdf = test::robotsDir() + "/panda/panda.srdf";
  const Model m = loadModel(talos, {true});
  CollisionModel c = loadCollisionModel(m, talos);
  const size_t before = c.pairs.size();
  std::string message;
  try {
    removeDisabledPairs(m, c, loadSrdf(panda_srdf));
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("SRDF file '" + panda_srdf + "': disable_collisions names link 'panda_"), std::string::npos)
      << message;
  EXPECT_NE(message.find("that robot '" + m.name + "'"), std::string::npos) << message;
  EXPECT_NE(message.find("(and 10 other links)"), std::string::npos) << message;  // 11 distinct links
  EXPECT_NE(message.find("an SRDF of another robot?"), std::string::npos) << message;
  EXPECT_EQ(c.pairs.size(), before);
}

TEST(Meshes, MirroredHullIsValidAndContainsAllVertices) {
  const std::string dir = test::robotsDir() + "/talos/";
  const Model m = loadModel(dir + "talos_reduced.urdf", {true});
  const CollisionModel c = loadCollisionModel(m, dir + "talos_reduced.urdf");
  int checked = 0;
  for (const auto& b : c.bodies) {
    if (b.shape.type != ShapeType::kConvex) continue;
    const TriangleMesh mesh = loadMesh(b.shape.mesh_file, b.shape.scale);
    const ConvexHull hull = computeConvexHull(mesh.vertices);
    // Closed surface: V - E + F = 2 with E = 3F/2.
    EXPECT_EQ(static_cast<int>(hull.vertices.size()) - static_cast<int>(hull.triangles.size()) / 2, 2) << b.name;
    double extent = 0.0;
    for (const auto& v : mesh.vertices) extent = std::max(extent, v.norm());
    for (const auto& t : hull.triangles) {
      const Eigen::Vector3d n = (hull.vertices[t[1]] - hull.vertices[t[0]]).cross(hull.vertices[t[2]] - hull.vertices[t[0]]);
      ASSERT_GT(n.norm(), 0.0);
      const Eigen::Vector3d u = n.normalized();
      double worst = -1e9;
      for (const auto& v : mesh.vertices) worst = std::max(worst, u.dot(v - hull.vertices[t[0]]));
      EXPECT_LT(worst, 1e-9 * std::max(1.0, extent)) << b.name << ": a vertex outside a hull face (winding)";
    }
    EXPECT_EQ(b.exact_hull_vertices, static_cast<int>(hull.vertices.size()));
    // The simplified hull given to FCL contains the exact one (every mesh vertex is inside all
    // its faces), has fewer vertices, and reaches at most hull_inflation beyond it.
    ASSERT_TRUE(b.hull_graph);
    const ConvexHull simple = computeConvexHull(b.hull_graph->vertices);
    EXPECT_LE(b.hull_vertices, b.exact_hull_vertices) << b.name;
    for (const auto& t : simple.triangles) {
      const auto& V = simple.vertices;
      const Eigen::Vector3d u = (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]).normalized();
      double worst = -1e9;
      for (const auto& v : mesh.vertices) worst = std::max(worst, u.dot(v - V[t[0]]));
      EXPECT_LT(worst, 1e-9 * std::max(1.0, extent)) << b.name << ": the simplified hull cuts the mesh";
    }
    double reach = 0.0;
    for (const auto& v : simple.vertices) reach = std::max(reach, distanceToHull(hull, v));
    EXPECT_NEAR(reach, b.hull_inflation, 1e-9) << b.name;
    EXPECT_LE(b.hull_inflation, 1.5 * kDefaultHullTolerance) << b.name;
    ++checked;
  }
  EXPECT_EQ(checked, 47);
}

TEST(Meshes, SimplifiedHullOfASphere) {
  // 2000 points on a sphere of radius 0.1: the containing polytope stays within 1.5x the
  // tolerance of the exact hull, with far fewer vertices; tolerance 0 keeps the hull.
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 2000; ++i) p.push_back(0.1 * Eigen::Vector3d::Random().normalized());
  const ConvexHull exact = computeConvexHull(p);
  for (double tol : {0.002, 0.005}) {  // (1 mm would need more than the 256-plane cap)
    double inflation = -1.0;
    const ConvexHull s = simplifyConvexHull(exact, tol, 256, &inflation);
    EXPECT_LT(s.vertices.size(), exact.vertices.size() / 4) << tol;
    EXPECT_GT(inflation, 0.0);
    EXPECT_LE(inflation, 1.5 * tol);
    for (const auto& v : s.vertices) EXPECT_LE(v.norm(), 0.1 + inflation + 1e-12);
    for (const auto& t : s.triangles) {  // every input point inside every face
      const Eigen::Vector3d u = (s.vertices[t[1]] - s.vertices[t[0]]).cross(s.vertices[t[2]] - s.vertices[t[0]]).normalized();
      for (const auto& x : p) ASSERT_LT(u.dot(x - s.vertices[t[0]]), 1e-12);
    }
  }
  double inflation = -1.0;
  EXPECT_EQ(simplifyConvexHull(exact, 0.0, 256, &inflation).vertices.size(), exact.vertices.size());
  EXPECT_EQ(inflation, 0.0);
}

TEST(Meshes, CubeHull) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 8; ++i) p.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  for (int i = 0; i < 200; ++i) p.push_back(Eigen::Vector3d::Random().cwiseAbs() * 0.999);
  p.emplace_back(0.5, 0.5, 1.0);  // on a face: dropped
  const ConvexHull h = computeConvexHull(p);
  // The 8 corners are vertices; a point on a face may stay if it came before the corners.
  EXPECT_GE(h.vertices.size(), 8u);
  EXPECT_LE(h.vertices.size(), 9u);
  double volume = 0.0;  // divergence theorem, outward triangles
  for (const auto& t : h.triangles)
    volume += h.vertices[t[0]].dot(h.vertices[t[1]].cross(h.vertices[t[2]])) / 6.0;
  EXPECT_NEAR(volume, 1.0, 1e-12);
  std::vector<Eigen::Vector3d> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  EXPECT_THROW(computeConvexHull(flat), std::invalid_argument);
}

TEST(Meshes, IcubColladaIsZUp) {
  // iCub is only in ../shared/robots (CI has it): a missing copy is a failure, not a skip.
  const std::string found = test::icubDir();
  ASSERT_FALSE(found.empty()) << "iCub not found in " << test::robotsDir() << "/icub nor " << HQP_SHARED_ROBOTS_DIR
                              << "/icub";
  const std::string dir = found + "/";
  const Model m = loadModel(dir + "icub.urdf", {true});
  const CollisionModel c = loadCollisionModel(m, dir + "icub.urdf");
  const CollisionBody& thigh = c.bodies[c.bodyId("l_upper_leg")];
  const TriangleMesh mesh = loadMesh(thigh.shape.mesh_file);
  // In the link frame the thigh must reach down to the knee (joint origin at y = -0.2236).
  double min_y = 0.0;
  for (const auto& v : mesh.vertices) min_y = std::min(min_y, (thigh.X_JG * v).y());
  EXPECT_LT(min_y, -0.2);
  const Eigen::Vector3d knee = m.joints[m.jointId("l_knee")].X_PJ.translation();
  EXPECT_NEAR(knee.y(), -0.2236, 1e-9);
}
