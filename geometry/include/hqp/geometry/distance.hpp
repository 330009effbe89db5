#pragma once
// Signed distances of the enabled collision pairs, witness points, normals and distance
// Jacobians, and the velocity-damper rows built from them.

#include <fcl/narrowphase/distance_request.h>
#include <fcl/narrowphase/distance_result.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/data.hpp"
#include "hqp/geometry/hull_walk.hpp"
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
  /// Hulls: the last support vertex of body 1 / 2 in this pair's narrow phase, next to the
  /// witness (where fillPlaneDamperRows' walks on the hull start); 0 otherwise.
  int vertex1 = 0, vertex2 = 0;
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
  std::vector<std::pair<double, int>> plane_candidates;  ///< scratch of fillPlaneDamperRows (reserved)
  HullWalk hull_walk;  ///< scratch of fillPlaneDamperRows: hull vertices near a plane (reserved)
  /// Narrow phase: false (default) runs FCL's libccd GJK (fcl::detail::GJKDistance, the GJK
  /// behind fcl::distance with GST_LIBCCD) with our own support functions (hill climbing on the
  /// hull's vertex graph from the last extreme vertex, without allocation); its separated answers
  /// are checked (below), and overlapping shapes go to our certified GJK + EPA
  /// (geometry/src/epa_penetration.hpp: libccd's EPA can abort the process). true calls
  /// fcl::distance() with `request` (for comparison only: it runs libccd's EPA).
  bool use_fcl_distance = false;
  fcl::DistanceRequestd request;            ///< its distance_tolerance is also used when false
  fcl::DistanceResultd result;
  /// libccd's separated answers are checked against the separating-plane bound along their
  /// normal (their support points along -n on body 1 and n on body 2); where that bound is more
  /// than certify_tolerance below the distance, a certified GJK (gjk_distance.hpp) replaces the
  /// answer. Counts since construction (or since the caller last reset them):
  int num_recomputed = 0;    ///< libccd answers replaced by the certified GJK
  int num_uncertified = 0;   ///< neither certified: the smaller, conservative bound was used
  double certify_tolerance = 1e-6;  ///< metres
};

struct DistanceOptions {
  double margin = 0.05;  ///< activation margin d_i, metres: pairs farther apart are skipped
};

/// For every pair of collision.pairs with signed distance <= options.margin, fills
/// cdata.distances[0 .. num_active) (distance, witness points, normal, J_d). Far pairs are
/// rejected before FCL runs by passesBroadPhase(). Precondition: forwardKinematics(q).
/// Returns num_active. Does not allocate, in penetration too (test_no_allocation; use_fcl_distance
/// allocates).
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
///   J_d u >= -xi (d - d_s) / (d_i - d_s)   for pairs with d <= d_inc (d_inc >= d_i).
/// Between d_i and d_inc the same formula allows an approach faster than xi: a looser damper,
/// still valid, inactive unless the pair closes fast. Why rows beyond d_i at all: a consumer
/// that acts on rows computed some states ago (a loaded graph) must already have a row for a
/// pair that was beyond d_i at that state but can reach d_s before a newer block arrives.
struct DamperParams {
  double d_i = 0.05;   ///< influence distance, metres
  double d_s = 0.005;  ///< security distance, metres (d_s < d_i)
  double xi = 1.0;     ///< convergence gain (per unit of u's time, e.g. 1/s for velocities)
  double d_inc = 0.0;  ///< inclusion distance, metres: pairs up to it get a row; below d_i (0): d_i
  /// The distance up to which pairs (and plane-row guest vertices) get a row: max(d_i, d_inc).
  double inclusion() const { return d_inc > d_i ? d_inc : d_i; }
};

/// Lower bound of the damper row for one distance: -xi (d - d_s) / (d_i - d_s).
double damperLowerBound(const PairDistance& distance, const DamperParams& params);

/// What one damper row is (fillDamperRows(), fillPlaneDamperRows()): stable across steps, so
/// that it can name the row (writeDamperRowName) for the solver's time warm start.
struct PlaneRowInfo {
  int distance = -1;  ///< index into cdata.distances (its pair: distances[distance].pair)
  int guest = 0;      ///< 1 or 2: the row is guest vertex `vertex` of that body; 0: the witness row (J_d)
  int vertex = -1;
};

/// Fills rows A (num_active x nv, caller-sized >= rows) and lb with J_d u >= lb for the
/// active distances with d <= params.inclusion() (computeDistances' margin must be at least that). Returns the number of rows written. info (optional, A.rows()
/// entries): what each row is (all witness rows).
int fillDamperRows(const CollisionData& cdata, const DamperParams& params, Eigen::Ref<Eigen::MatrixXd> A,
                   Eigen::Ref<Eigen::VectorXd> lb, PlaneRowInfo* info = nullptr);

/// The row's name: "bodyA|bodyB" for a witness row, "bodyA|bodyB:<guest>v<vertex>" for a plane
/// row. Written into out: no allocation once out has the capacity.
void writeDamperRowName(std::string& out, const CollisionModel& collision, const CollisionData& cdata,
                        const PlaneRowInfo& row);

/// Options of fillPlaneDamperRows().
struct PlaneDamperOptions {
  /// At most this many rows per pair (the guest vertices closest to the plane first).
  int max_rows_per_pair = 4;
  /// A body's vertices within this (metres) of its supporting plane form its closest feature
  /// (1: vertex, 2: edge, more: face); the body with the larger feature carries the plane.
  double feature_tolerance = 1e-6;
};

/// Velocity-damper rows that stay valid where the closest features of a pair are not unique.
///
/// Why: the distance of two polytopes is only piecewise smooth. Where a face of one body is
/// nearly parallel to an edge or a face of the other, several witness points are (nearly) the
/// closest, GJK returns one of them, and J_d (that point's gradient) says nothing about the
/// others: a solver that satisfies the single row J_d u >= lb can rotate the body about the
/// witness and bring another vertex closer (measured on TALOS, docs/paper-reproduction.md: the
/// gripper's two end vertices alternate as witness on the torso hull, and the distance went to
/// 3 mm for d_s = 5 mm with every row satisfied).
///
/// What: for each active pair with d <= params.inclusion(), the plane through the host's witness point with the
/// pair's normal supports the host body, and it stays a supporting plane when attached to the
/// host (rigid motion). So d(q') >= min_j g_j(q') at every q', g_j the gap of guest vertex y_j
/// to that plane (towards the guest), with equality at q (the guest's closest vertices lie on
/// the plane). One damper row per guest vertex with g_j <= params.inclusion() (the
/// max_rows_per_pair closest):
///   n^T (J_host(y_j) - J_guest(y_j)) u >= -xi (g_j - d_s) / (d_i - d_s)   (signs as J_d: body 1 - body 2)
/// keeps that lower bound, hence d, above d_s to first order, whichever vertex becomes closest.
/// The host is the body with the higher-dimensional closest feature (a face against an edge), of
/// equal ones the larger: the bound is then tight to first order where the guest's closest
/// vertices lie over the host's feature (any other plane would only be conservative, never
/// unsafe). The guest needs vertices (convex hull or box); a round guest (smooth distance) or a
/// penetrating pair (no supporting plane) gives its single J_d row, as fillDamperRows().
/// info (optional, A.rows() entries): what each row is (stable across steps: row names, warm start).
/// Precondition: computeDistances() at the same configuration (cdata, data). Returns the rows
/// written (at most A.rows()). Does not allocate.
int fillPlaneDamperRows(const Model& model, const Data& data, const CollisionModel& collision, CollisionData& cdata,
                        const DamperParams& params, const PlaneDamperOptions& options, Eigen::Ref<Eigen::MatrixXd> A,
                        Eigen::Ref<Eigen::VectorXd> lb, PlaneRowInfo* info = nullptr);

}  // namespace hqp::geometry
