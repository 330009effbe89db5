// Bad files and names give exceptions whose messages name the culprit.
#include <gtest/gtest.h>

#include <fstream>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/srdf.hpp"
#include "robots.hpp"

using namespace hqp::geometry;

namespace {
template <class F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Errors, MissingAndMalformedFiles) {
  EXPECT_NE(messageOf([] { loadModel("/nonexistent/robot.urdf"); }).find("/nonexistent/robot.urdf"), std::string::npos);
  const std::string bad = test::dataDir() + "/malformed.urdf";
  EXPECT_NE(messageOf([&] { loadModel(bad); }).find("malformed URDF file"), std::string::npos);
  EXPECT_NE(messageOf([] { loadSrdf("/nonexistent/x.srdf"); }).find("/nonexistent/x.srdf"), std::string::npos);
  EXPECT_NE(messageOf([&] { loadSrdf(bad); }).find("SRDF"), std::string::npos);
}

TEST(Errors, MissingMeshNamesLinkAndFile) {
  const std::string urdf = test::dataDir() + "/missing_mesh.urdf";
  const Model m = loadModel(urdf);
  const std::string msg = messageOf([&] { loadCollisionModel(m, urdf); });
  EXPECT_NE(msg.find("link 'arm'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no_such_mesh.stl"), std::string::npos) << msg;
}

TEST(Errors, PackageUrisResolveThroughSearchPath) {
  const std::string urdf = test::dataDir() + "/package_mesh.urdf";
  const Model m = loadModel(urdf);
  EXPECT_NE(messageOf([&] { loadCollisionModel(m, urdf); }).find("package://"), std::string::npos);
  CollisionOptions o;
  o.package_dirs = {test::robotsDir()};
  const CollisionModel c = loadCollisionModel(m, urdf, o);
  ASSERT_EQ(c.bodies.size(), 1u);
  EXPECT_EQ(c.bodies[0].shape.type, ShapeType::kConvex);
  EXPECT_GT(c.bodies[0].hull_vertices, 10);
}

// Values that were skipped without a word: a negative mass (the CoM then ignored the link) and
// a negative velocity limit (read as no limit, as 0 still is).
TEST(Errors, NegativeMassAndVelocityLimitNameTheLinkAndJoint) {
  const std::string dir = ::testing::TempDir();
  auto urdf = [&](const std::string& name, const std::string& mass, const std::string& velocity) {
    const std::string path = dir + "/" + name + ".urdf";
    std::ofstream(path) << "<robot name='r'><link name='a'/><link name='b'><inertial><mass value='" << mass
                        << "'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>"
                        << "<joint name='j1' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/>"
                        << "<limit lower='-1' upper='1' velocity='" << velocity << "' effort='1'/></joint></robot>";
    return path;
  };
  EXPECT_EQ(messageOf([&] { loadModel(urdf("neg_mass", "-1", "1")); }), "URDF link 'b': mass -1 is negative");
  EXPECT_EQ(messageOf([&] { loadModel(urdf("neg_vel", "1", "-2")); }),
            "URDF joint 'j1': velocity limit -2 is negative (0 means none)");
  const Model ok = loadModel(urdf("zero_vel", "0", "0"));  // both 0: allowed, no limit, no mass
  EXPECT_GT(ok.joints.back().v_max, 1e100);
  EXPECT_EQ(ok.total_mass, 0.0);
  EXPECT_EQ(loadModel(urdf("good", "2.5", "3")).joints.back().v_max, 3.0);
}

TEST(Errors, UnknownNames) {
  const Model m = loadModel(test::dataDir() + "/planar_2link.urdf");
  EXPECT_NE(messageOf([&] { m.frameId("no_frame"); }).find("no_frame"), std::string::npos);
  EXPECT_NE(messageOf([&] { m.jointId("no_joint"); }).find("no_joint"), std::string::npos);
  EXPECT_THROW(m.frameId("no_frame"), std::out_of_range);
}
