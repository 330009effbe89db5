#pragma once
// Signed distances of the enabled collision pairs, witness points, normals and distance
// Jacobians, and the velocity-damper rows built from them.

#include <fcl/narrowphase/distance_request.h>
#include <fcl/narrowphase/distance_result.h>

#include <Eigen/Core>
#include <vector>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/data.hpp"
#include "hqp/geometry/model.hpp"

namespace hqp::geometry {

/// Distance of one pair (first = body 1, second = body 2), all in W.
struct PairDistance {
  int pair = -1;                 ///< index into CollisionModel::pairs
  double distance = 0.0;         ///< signed distance d, metres (negative: penetration depth)
  Eigen::Vector3d p_W1 = Eigen::Vector3d::Zero();  ///< witness point on body 1
  Eigen::Vector3d p_W2 = Eigen::Vector3d::Zero();  ///< witness point on body 2
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< unit normal from body 2 to body 1
  Eigen::RowVectorXd J_d;        ///< 1 x nv, d_dot = J_d v; J_d = n^T (J_p1 - J_p2)
};

/// Buffers of computeDistances(). Construct after the CollisionModel is complete.
struct CollisionData {
  CollisionData(const Model& model, const CollisionModel& collision);

  std::vector<Eigen::Isometry3d> X_WG;      ///< geometry poses (after computeDistances)
  std::vector<Eigen::Vector3d> p_WS;        ///< bounding sphere centres
  std::vector<Eigen::Matrix3d> R_WB;        ///< bounding box orientations
  std::vector<Eigen::Vector3d> p_WB;        ///< bounding box centres
  std::vector<PairDistance> distances;      ///< first num_active entries are valid
  int num_active = 0;                       ///< pairs with d <= margin
  int num_narrow_phase = 0;                 ///< pairs that passed the broad phase
  std::vector<int> support_seed;            ///< per body: last extreme hull vertex (warm start)
  Eigen::Matrix3Xd J_tmp;                   ///< scratch, 3 x nv
  /// Narrow phase: false (default) runs FCL's libccd GJK/EPA (fcl::detail::GJKSignedDistance,
  /// the routine behind fcl::distance with GST_LIBCCD and signed distance) with our own support
  /// functions: hill climbing on the hull's vertex graph from the last extreme vertex, without
  /// allocation. true calls fcl::distance() with `request` (for comparison).
  bool use_fcl_distance = false;
  fcl::DistanceRequestd request;            ///< its distance_tolerance is also used when false
  fcl::DistanceResultd result;
};

struct DistanceOptions {
  double margin = 0.05;  ///< activation margin d_i, metres: pairs farther apart are skipped
};

/// For every pair of collision.pairs with signed distance <= options.margin, fills
/// cdata.distances[0 .. num_active) (distance, witness points, normal, J_d). Far pairs are
/// rejected before FCL runs by passesBroadPhase(). Precondition: forwardKinematics(q).
/// Returns num_active. Does not allocate while no pair penetrates (test_no_allocation); libccd's
/// EPA, run for penetrating pairs, mallocs its polytope (and use_fcl_distance allocates).
int computeDistances(const Model& model, const Data& data, const CollisionModel& collision,
                     CollisionData& cdata, const DistanceOptions& options = {});

/// Distance of one pair (index into collision.pairs), whatever its distance, into `out`
/// (out.J_d must have nv columns). Uses cdata.X_WG, so call computeDistances() or
/// updateGeometryPlacements() first at the same configuration.
void computePairDistance(const Model& model, const Data& data, const CollisionModel& collision,
                         CollisionData& cdata, int pair, PairDistance& out);

/// Broad-phase test of one pair at the placements in cdata (after updateGeometryPlacements):
/// false only when the pair is certainly farther apart than `margin`: its bounding spheres, or
/// its oriented bounding boxes (separating-axis test, 15 axes: a gap along an axis is a lower
/// bound of the distance), are more than `margin` apart.
bool passesBroadPhase(const CollisionModel& collision, const CollisionData& cdata, int pair, double margin);

/// Updates cdata.X_WG and the bounding-sphere centres from the joint placements in data.
void updateGeometryPlacements(const Data& data, const CollisionModel& collision, CollisionData& cdata);

/// Velocity damper (Faverjon and Tournassoud; Kanoun et al.):
///   J_d u >= -xi (d - d_s) / (d_i - d_s)   for pairs with d <= d_i.
struct DamperParams {
  double d_i = 0.05;   ///< influence distance, metres
  double d_s = 0.005;  ///< security distance, metres (d_s < d_i)
  double xi = 1.0;     ///< convergence gain (per unit of u's time, e.g. 1/s for velocities)
};

/// Lower bound of the damper row for one distance: -xi (d - d_s) / (d_i - d_s).
double damperLowerBound(const PairDistance& distance, const DamperParams& params);

/// Fills rows A (num_active x nv, caller-sized >= rows) and lb with J_d u >= lb for the
/// active distances with d <= d_i. Returns the number of rows written.
int fillDamperRows(const CollisionData& cdata, const DamperParams& params, Eigen::Ref<Eigen::MatrixXd> A,
                   Eigen::Ref<Eigen::VectorXd> lb);

}  // namespace hqp::geometry
