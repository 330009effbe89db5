// hqp-geometry-bench: FK + whole-body-stack Jacobians and the full self-collision pass on TALOS
// and Panda. Plain chrono harness; prints median and p99 in microseconds.
//   hqp-geometry-bench [ROBOTS_DIR] [--iterations N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/distance.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "hqp/geometry/srdf.hpp"

using namespace hqp::geometry;
using Clock = std::chrono::steady_clock;

namespace {

template <class F>
void report(const char* name, int iterations, F&& f) {
  std::vector<double> us(iterations);
  for (int i = 0; i < 50; ++i) f(i);  // warm-up
  for (int i = 0; i < iterations; ++i) {
    const auto t0 = Clock::now();
    f(i);
    us[i] = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  }
  std::sort(us.begin(), us.end());
  std::printf("  %-46s median %8.2f us   p99 %8.2f us\n", name, us[iterations / 2],
              us[std::min(iterations - 1, iterations * 99 / 100)]);
}

void bench(const std::string& label, const std::string& urdf, const std::string& srdf, bool free_flyer,
           const std::vector<std::string>& task_frames, const char* posture, int iterations) {
  const Model m = loadModel(urdf, {free_flyer});
  CollisionModel c = loadCollisionModel(m, urdf);
  removeDisabledPairs(c, loadSrdf(srdf));
  const Srdf s = loadSrdf(srdf);
  Data d(m);
  CollisionData cd(m, c);
  std::vector<int> frames;
  for (const auto& f : task_frames) frames.push_back(m.frameId(f));
  Matrix6X J(6, m.nv);
  const Eigen::VectorXd q0 = groupStateConfiguration(m, s, posture);
  // Configurations: the posture plus small random perturbations (new input at every call).
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < 64; ++k) {
    Eigen::VectorXd v = 0.05 * Eigen::VectorXd::Random(m.nv);
    Eigen::VectorXd q(m.nq);
    integrate(m, q0, v, 1.0, q);
    qs.push_back(q);
  }
  int hull_vertices = 0;
  for (const auto& b : c.bodies) hull_vertices += b.hull_vertices;
  std::printf("%s: nq %d nv %d, %zu collision bodies (%d hull vertices), %zu enabled pairs, posture '%s'\n",
              label.c_str(), m.nq, m.nv, c.bodies.size(), hull_vertices, c.pairs.size(), posture);
  report("FK + frame Jacobians + CoM Jacobian", iterations, [&](int i) {
    forwardKinematics(m, d, qs[i % qs.size()]);
    for (int f : frames) frameJacobian(m, d, f, ReferenceFrame::kWorldAligned, J);
    centerOfMassJacobian(m, d);
  });
  long narrow = 0, active = 0;
  for (double margin : {0.02, 0.05}) {
    DistanceOptions opt;
    opt.margin = margin;
    narrow = active = 0;
    char name[96];
    std::snprintf(name, sizeof name, "self-collision pass, margin %.0f mm (FK incl.)", margin * 1000);
    report(name, iterations, [&](int i) {
      forwardKinematics(m, d, qs[i % qs.size()]);
      active += computeDistances(m, d, c, cd, opt);
      narrow += cd.num_narrow_phase;
    });
    std::printf("    per pass: %.1f pairs past the broad phase, %.1f within the margin\n",
                double(narrow) / (iterations + 50), double(active) / (iterations + 50));
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = HQP_GEOMETRY_ROBOTS_DIR;
  int iterations = 2000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--iterations") && i + 1 < argc) iterations = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--help")) {
      std::printf("usage: hqp-geometry-bench [ROBOTS_DIR] [--iterations N]\n");
      return 0;
    } else dir = argv[i];
  }
  try {
    bench("TALOS", dir + "/talos/talos_reduced.urdf", dir + "/talos/talos.srdf", true,
          {"leg_left_6_link", "leg_right_6_link", "arm_left_7_link", "arm_right_7_link", "torso_2_link"},
          "half_sitting", iterations);
    bench("Panda", dir + "/panda/panda.urdf", dir + "/panda/panda.srdf", false, {"panda_hand"}, "default",
          iterations);
    bench("Panda (capsules)", dir + "/panda/panda_collision.urdf", dir + "/panda/panda.srdf", false,
          {"panda_hand"}, "default", iterations);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hqp-geometry-bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
