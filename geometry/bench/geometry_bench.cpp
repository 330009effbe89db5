// hqp-geometry-bench: FK + whole-body-stack Jacobians and the full self-collision pass on TALOS
// and Panda. Plain chrono harness; prints median and p99 in microseconds.
//   hqp-geometry-bench [ROBOTS_DIR] [--iterations N]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

CollisionOptions g_collision_options;
double g_tolerance = 0.0;  // 0: CollisionData's default
bool g_use_fcl = false, g_indep = false;

long involuntarySwitches() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return u.ru_nivcsw;
}

/// Times f over `iterations` calls; prints median and p99, and the p99 and max of the calls
/// during which the thread was not preempted (no involuntary context switch): on a shared
/// machine the plain p99 mostly measures the other processes.
template <class F>
void report(const char* name, int iterations, F&& f) {
  std::vector<double> us(iterations), clean;
  clean.reserve(iterations);
  for (int i = 0; i < 50; ++i) f(i);  // warm-up
  for (int i = 0; i < iterations; ++i) {
    const long sw = involuntarySwitches();
    const auto t0 = Clock::now();
    f(i);
    us[i] = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (involuntarySwitches() == sw) clean.push_back(us[i]);
  }
  std::sort(us.begin(), us.end());
  std::sort(clean.begin(), clean.end());
  const auto p99 = [](const std::vector<double>& v) { return v[std::min(v.size() - 1, v.size() * 99 / 100)]; };
  std::printf("  %-46s median %8.2f us   p99 %8.2f us\n", name, us[iterations / 2], p99(us));
  if (!clean.empty())
    std::printf("  %-46s %d preempted; others: p99 %8.2f us, max %8.2f us\n", "", iterations - int(clean.size()),
                p99(clean), clean.back());
}

void bench(const std::string& label, const std::string& urdf, const std::string& srdf, bool free_flyer,
           const std::vector<std::string>& task_frames, const char* posture, int iterations) {
  const Model m = loadModel(urdf, {free_flyer});
  CollisionModel c = loadCollisionModel(m, urdf, g_collision_options);
  removeDisabledPairs(m, c, loadSrdf(srdf));
  const Srdf s = loadSrdf(srdf);
  Data d(m);
  CollisionData cd(m, c);
  if (g_tolerance > 0) cd.request.distance_tolerance = g_tolerance;
  cd.use_fcl_distance = g_use_fcl || g_indep;
  if (g_indep) cd.request.gjk_solver_type = fcl::GST_INDEP;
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
  int hull_vertices = 0, exact_vertices = 0;
  double inflation = 0.0;
  for (const auto& b : c.bodies) {
    hull_vertices += b.hull_vertices, exact_vertices += b.exact_hull_vertices;
    inflation = std::max(inflation, b.hull_inflation);
  }
  std::printf("%s: nq %d nv %d, %zu collision bodies (%d hull vertices; exact hulls %d, tolerance %.1f mm, "
              "max inflation %.2f mm), %zu enabled pairs, posture '%s'\n",
              label.c_str(), m.nq, m.nv, c.bodies.size(), hull_vertices, exact_vertices,
              g_collision_options.hull_tolerance * 1e3, inflation * 1e3, c.pairs.size(), posture);
  report("FK + frame Jacobians + CoM Jacobian", iterations, [&](int i) {
    forwardKinematics(m, d, qs[i % qs.size()]);
    for (int f : frames) frameJacobian(m, d, f, ReferenceFrame::kWorldAligned, J);
    centerOfMassJacobian(m, d);
  });
  long narrow = 0, active = 0;
  // 0.19: collision's default inclusion distance d_inc (rows up to it: 20 states of block lag at
  // 7 m/s, docs/components.md), 0.12 half that lag (Panda's setting): the cost of a larger margin.
  for (double margin : {0.02, 0.05, 0.12, 0.19}) {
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
  // The collision process's pass with its defaults (components/collision: d_i 0.05, d_s 0.005,
  // d_inc 0.19, plane rows, at most 4 per pair): the distances, then the plane damper rows.
  DistanceOptions opt;
  opt.margin = 0.19;
  DamperParams params;
  params.d_inc = 0.19;
  const PlaneDamperOptions plane;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(c.pairs.size()) * plane.max_rows_per_pair, m.nv);
  Eigen::VectorXd lb(A.rows());
  long rows = 0;
  report("distances + plane damper rows, d_inc 190 mm", iterations, [&](int i) {
    forwardKinematics(m, d, qs[i % qs.size()]);
    computeDistances(m, d, c, cd, opt);
    rows += fillPlaneDamperRows(m, d, c, cd, params, plane, A, lb);
  });
  std::printf("    per pass: %.1f plane rows\n", double(rows) / (iterations + 50));
  // The plane rows alone: each configuration's kinematics and distances computed beforehand.
  std::vector<Data> datas;
  std::vector<CollisionData> cdatas;
  for (const auto& q : qs) {
    datas.emplace_back(m);
    cdatas.emplace_back(m, c);
    forwardKinematics(m, datas.back(), q);
    computeDistances(m, datas.back(), c, cdatas.back(), opt);
  }
  report("plane damper rows alone, d_inc 190 mm", iterations, [&](int i) {
    fillPlaneDamperRows(m, datas[i % qs.size()], c, cdatas[i % qs.size()], params, plane, A, lb);
  });
}


/// --profile: per-pair narrow-phase cost on TALOS over the bench configurations (margin 50 mm),
/// each pair timed `repeats` times (min = its deterministic cost, max = with noise), and the
/// passes that were preempted (involuntary context switches during the pass).
void profile(const std::string& urdf, const std::string& srdf, const char* posture, int repeats) {
  const Model m = loadModel(urdf, {true});
  CollisionModel c = loadCollisionModel(m, urdf, g_collision_options);
  const Srdf s = loadSrdf(srdf);
  removeDisabledPairs(m, c, s);
  Data d(m);
  CollisionData cd(m, c);
  if (g_tolerance > 0) cd.request.distance_tolerance = g_tolerance;
  cd.use_fcl_distance = g_use_fcl;
  std::vector<std::pair<double, int>> pass_us;  // (min time of the pass, penetrating pairs)
  const Eigen::VectorXd q0 = groupStateConfiguration(m, s, posture);
  struct Stat { double min_sum = 0, worst = 0, dmin = 1e9; int n = 0, pen = 0; };
  std::vector<Stat> st(c.pairs.size());
  PairDistance out;
  out.J_d = Eigen::RowVectorXd::Zero(m.nv);
  DistanceOptions opt;
  opt.margin = 0.05;
  double total_min = 0.0;
  int passes = 0, passed = 0;
  for (int k = 0; k < 64; ++k) {
    Eigen::VectorXd v = 0.05 * Eigen::VectorXd::Random(m.nv);
    Eigen::VectorXd q(m.nq);
    integrate(m, q0, v, 1.0, q);
    forwardKinematics(m, d, q);
    double tpass = 1e30;
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = Clock::now();
      computeDistances(m, d, c, cd, opt);
      tpass = std::min(tpass, std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
    int pen = 0;
    for (int a = 0; a < cd.num_active; ++a) pen += cd.distances[a].distance < 0;
    pass_us.push_back({tpass, pen});
    ++passes;
    for (int p = 0; p < static_cast<int>(c.pairs.size()); ++p) {
      if (!passesBroadPhase(c, cd, p, opt.margin)) continue;
      ++passed;
      double tmin = 1e30, tmax = 0;
      for (int r = 0; r < repeats; ++r) {
        const auto t0 = Clock::now();
        computePairDistance(m, d, c, cd, p, out);
        const double t = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
        tmin = std::min(tmin, t), tmax = std::max(tmax, t);
      }
      Stat& a = st[p];
      a.min_sum += tmin, a.worst = std::max(a.worst, tmin), a.dmin = std::min(a.dmin, out.distance);
      ++a.n, a.pen += out.distance < 0;
      total_min += tmin;
    }
  }
  std::sort(pass_us.begin(), pass_us.end());
  std::printf("TALOS passes (distances only, min of %d repeats): median %.1f us; slowest:", repeats,
              pass_us[pass_us.size() / 2].first);
  for (size_t i = pass_us.size() - 5; i < pass_us.size(); ++i)
    std::printf(" %.1f us (%d penetrating)", pass_us[i].first, pass_us[i].second);
  std::printf("\n");
  std::vector<int> order(c.pairs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return st[a].worst > st[b].worst; });
  std::printf("TALOS profile, margin 50 mm, 64 configurations: %.1f pairs past the broad phase, "
              "narrow phase %.1f us per pass (min of %d repeats)\n",
              double(passed) / passes, total_min / passes, repeats);
  std::printf("  %-44s %5s %5s %9s %9s %9s %4s\n", "pair (hull vertices)", "n", "pen", "mean us", "worst us",
              "min d mm", "");
  for (int i = 0; i < 25 && i < static_cast<int>(order.size()); ++i) {
    const Stat& a = st[order[i]];
    if (!a.n) break;
    const auto& b1 = c.bodies[c.pairs[order[i]].first];
    const auto& b2 = c.bodies[c.pairs[order[i]].second];
    char name[128];
    std::snprintf(name, sizeof name, "%s(%d) - %s(%d)", b1.name.c_str(), b1.hull_vertices, b2.name.c_str(),
                  b2.hull_vertices);
    std::printf("  %-44s %5d %5d %9.2f %9.2f %9.2f\n", name, a.n, a.pen, a.min_sum / a.n, a.worst, a.dmin * 1e3);
  }
}
}  // namespace

int main(int argc, char** argv) {
  std::string dir = HQP_GEOMETRY_ROBOTS_DIR;
  int iterations = 2000;
  bool do_profile = false;
  const char* usage =
      "usage: hqp-geometry-bench [ROBOTS_DIR] [--iterations N] [--hull-tolerance MM] [--tolerance GJK_TOL] [--fcl] "
      "[--indep] [--profile]\n";
  // A flag's value: a finite number spanning the whole text, else exit 2 naming the flag.
  auto number = [&](int& i, double min) {
    const char* flag = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "hqp-geometry-bench: %s needs a value\n%s", flag, usage);
      std::exit(2);
    }
    const char* text = argv[++i];
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (*text == '\0' || *end != '\0' || !std::isfinite(v) || v < min) {
      std::fprintf(stderr, "hqp-geometry-bench: %s: expected a number >= %g, got '%s'\n", flag, min, text);
      std::exit(2);
    }
    return v;
  };
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--iterations")) {
      const double v = number(i, 1);
      if (v != std::floor(v) || v > 1e9) {
        std::fprintf(stderr, "hqp-geometry-bench: --iterations: expected an integer >= 1, got '%s'\n", argv[i]);
        return 2;
      }
      iterations = static_cast<int>(v);
    } else if (!std::strcmp(argv[i], "--profile")) do_profile = true;
    else if (!std::strcmp(argv[i], "--fcl")) g_use_fcl = true;
    else if (!std::strcmp(argv[i], "--indep")) g_indep = true;
    else if (!std::strcmp(argv[i], "--tolerance")) g_tolerance = number(i, 0);
    else if (!std::strcmp(argv[i], "--hull-tolerance")) g_collision_options.hull_tolerance = 1e-3 * number(i, 0);
    else if (!std::strcmp(argv[i], "--help")) {
      std::printf("%s", usage);
      return 0;
    } else if (argv[i][0] == '-') {
      std::fprintf(stderr, "hqp-geometry-bench: unknown option '%s'\n%s", argv[i], usage);
      return 2;
    } else dir = argv[i];
  }
  try {
    if (do_profile) {
      profile(dir + "/talos/talos_reduced.urdf", dir + "/talos/talos.srdf", "half_sitting", 5);
      return 0;
    }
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
