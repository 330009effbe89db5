// Broad phase (bounding spheres), FCL narrow phase (GJK/EPA, libccd) and distance Jacobians.
#include "hqp/geometry/distance.hpp"

#include <fcl/narrowphase/distance.h>

#include "analytic_distance.hpp"
#include "hqp/geometry/kinematics.hpp"

namespace hqp::geometry {

CollisionData::CollisionData(const Model& model, const CollisionModel& collision)
    : X_WG(collision.bodies.size(), Eigen::Isometry3d::Identity()),
      p_WS(collision.bodies.size(), Eigen::Vector3d::Zero()),
      distances(collision.pairs.size()),
      J_tmp(Eigen::Matrix3Xd::Zero(3, model.nv)) {
  for (auto& d : distances) d.J_d = Eigen::RowVectorXd::Zero(model.nv);
  request.enable_nearest_points = true;
  request.enable_signed_distance = true;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  request.distance_tolerance = 1e-9;  // libccd GJK stop; 1e-6 (default) left ~2e-6 m of noise
}

void updateGeometryPlacements(const Data& data, const CollisionModel& collision, CollisionData& cdata) {
  const int nb = static_cast<int>(collision.bodies.size());
  for (int i = 0; i < nb; ++i) {
    const CollisionBody& b = collision.bodies[i];
    cdata.X_WG[i] = b.joint >= 0 ? data.X_WJ[b.joint] * b.X_JG : b.X_JG;
    cdata.p_WS[i] = cdata.X_WG[i] * b.p_GS;
  }
}

void computePairDistance(const Model& model, const Data& data, const CollisionModel& collision,
                         CollisionData& cdata, int pair, PairDistance& out) {
  const int i1 = collision.pairs[pair].first, i2 = collision.pairs[pair].second;
  const CollisionBody& b1 = collision.bodies[i1];
  const CollisionBody& b2 = collision.bodies[i2];
  const bool round1 = b1.shape.type == ShapeType::kSphere || b1.shape.type == ShapeType::kCapsule;
  const bool round2 = b2.shape.type == ShapeType::kSphere || b2.shape.type == ShapeType::kCapsule;
  out.pair = pair;
  if (round1 && round2) {
    const double h1 = b1.shape.type == ShapeType::kCapsule ? 0.5 * b1.shape.length : 0.0;
    const double h2 = b2.shape.type == ShapeType::kCapsule ? 0.5 * b2.shape.length : 0.0;
    out.distance = detail::capsuleDistance(cdata.X_WG[i1], b1.shape.radius, h1, cdata.X_WG[i2], b2.shape.radius,
                                           h2, out.p_W1, out.p_W2, out.n_W);
  } else {
    cdata.result.clear();
    const double d = fcl::distance(b1.geometry.get(), fcl::Transform3d(cdata.X_WG[i1].matrix()),
                                   b2.geometry.get(), fcl::Transform3d(cdata.X_WG[i2].matrix()),
                                   cdata.request, cdata.result);
    out.distance = d;
    out.p_W1 = cdata.result.nearest_points[0];
    out.p_W2 = cdata.result.nearest_points[1];
    const Eigen::Vector3d diff = out.p_W1 - out.p_W2;
    if (std::abs(d) > 1e-9 && diff.norm() > 1e-12) {
      out.n_W = (diff / d).normalized();  // from 2 to 1, both apart (d > 0) and in penetration (d < 0)
    } else {  // touching: fall back to the line between the bounding-sphere centres
      const Eigen::Vector3d c = cdata.p_WS[i1] - cdata.p_WS[i2];
      out.n_W = c.norm() > 1e-12 ? Eigen::Vector3d(c.normalized()) : Eigen::Vector3d::UnitZ();
    }
  }
  pointJacobian(model, data, b1.joint, out.p_W1, cdata.J_tmp, 1.0, false);
  pointJacobian(model, data, b2.joint, out.p_W2, cdata.J_tmp, -1.0, true);
  out.J_d.noalias() = out.n_W.transpose() * cdata.J_tmp;
}

int computeDistances(const Model& model, const Data& data, const CollisionModel& collision,
                     CollisionData& cdata, const DistanceOptions& options) {
  updateGeometryPlacements(data, collision, cdata);
  cdata.num_active = 0;
  cdata.num_narrow_phase = 0;
  const int np = static_cast<int>(collision.pairs.size());
  for (int k = 0; k < np; ++k) {
    const int i1 = collision.pairs[k].first, i2 = collision.pairs[k].second;
    const CollisionBody& b1 = collision.bodies[i1];
    const CollisionBody& b2 = collision.bodies[i2];
    // Broad phase: skip when the bounding spheres are farther apart than the margin.
    const double gap = (cdata.p_WS[i1] - cdata.p_WS[i2]).norm() - b1.bounding_radius - b2.bounding_radius;
    if (gap > options.margin) continue;
    ++cdata.num_narrow_phase;
    PairDistance& out = cdata.distances[cdata.num_active];
    computePairDistance(model, data, collision, cdata, k, out);
    if (out.distance <= options.margin) ++cdata.num_active;
  }
  return cdata.num_active;
}

double damperLowerBound(const PairDistance& distance, const DamperParams& p) {
  return -p.xi * (distance.distance - p.d_s) / (p.d_i - p.d_s);
}

int fillDamperRows(const CollisionData& cdata, const DamperParams& params, Eigen::Ref<Eigen::MatrixXd> A,
                   Eigen::Ref<Eigen::VectorXd> lb) {
  int rows = 0;
  for (int k = 0; k < cdata.num_active; ++k) {
    const PairDistance& d = cdata.distances[k];
    if (d.distance > params.d_i) continue;
    A.row(rows) = d.J_d;
    lb[rows] = damperLowerBound(d, params);
    ++rows;
  }
  return rows;
}

}  // namespace hqp::geometry
