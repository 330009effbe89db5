// Repeated FK, frame Jacobians and CoM Jacobian calls do not allocate (operator new counted).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "hqp/geometry/kinematics.hpp"
#include "robots.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace hqp::geometry;

TEST(NoAllocation, KinematicsLoop) {
  const std::string dir = test::robotsDir() + "/talos/";
  const Model m = loadModel(dir + "talos_reduced.urdf", {true});
  Data d(m);
  Matrix6X J(6, m.nv);
  const Eigen::VectorXd q = randomConfiguration(m, 5);
  const int frames[] = {m.frameId("leg_left_6_link"), m.frameId("arm_right_7_link")};
  const long before = g_allocations.load();
  for (int it = 0; it < 100; ++it) {
    forwardKinematics(m, d, q);
    for (int f : frames) {
      frameJacobian(m, d, f, ReferenceFrame::kWorldAligned, J);
      frameJacobian(m, d, f, ReferenceFrame::kLocal, J);
    }
    centerOfMassJacobian(m, d);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  std::vector<int> probe(3);  // the counter works
  EXPECT_GT(g_allocations.load() - before, 0);
}
