// Distance Jacobians by finite differences on every shipped robot (convex hulls of the meshes,
// boxes, cylinders, capsules), at random configurations, including near-contact and penetrating
// pairs when the draws produce them.
#include <gtest/gtest.h>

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
    removeDisabledPairs(c, loadSrdf(files.srdf));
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
