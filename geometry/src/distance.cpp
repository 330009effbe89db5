// Broad phase (bounding spheres, then oriented boxes), narrow phase (FCL's libccd GJK/EPA with our
// support functions) and distance Jacobians.
#include "hqp/geometry/distance.hpp"

#include <algorithm>
#include <charconv>

#include <fcl/narrowphase/detail/convexity_based_algorithm/gjk_libccd.h>
#include <fcl/narrowphase/distance.h>

#include "analytic_distance.hpp"
#include "epa_penetration.hpp"
#include "gjk_distance.hpp"
#include "hqp/geometry/kinematics.hpp"

namespace hqp::geometry {
namespace {

/// Separating-axis test of two oriented boxes (Gottschalk et al., OBBTree), with a margin: true
/// when along one of the 15 axes the projections are more than `margin` apart, which implies
/// that the boxes (and what they contain) are more than `margin` apart.
bool boxesFartherThan(const Eigen::Matrix3d& A, const Eigen::Vector3d& pa, const Eigen::Vector3d& a,
                      const Eigen::Matrix3d& B, const Eigen::Vector3d& pb, const Eigen::Vector3d& b, double margin) {
  const Eigen::Matrix3d R = A.transpose() * B;  // B's axes in A
  const Eigen::Vector3d t = A.transpose() * (pb - pa);
  const Eigen::Matrix3d Ra = R.cwiseAbs();
  for (int i = 0; i < 3; ++i)  // A's face normals
    if (std::abs(t[i]) - a[i] - Ra.row(i).dot(b) > margin) return true;
  for (int j = 0; j < 3; ++j)  // B's face normals
    if (std::abs(t.dot(R.col(j))) - b[j] - Ra.col(j).dot(a) > margin) return true;
  for (int i = 0; i < 3; ++i) {  // edge-edge axes A_i x B_j (length sqrt(1 - R_ij^2))
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double len2 = 1.0 - R(i, j) * R(i, j);
      if (len2 < 1e-12) continue;  // parallel axes: covered by the face normals
      const double dist = std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j));
      const double ra = a[i1] * Ra(i2, j) + a[i2] * Ra(i1, j);
      const double rb = b[j1] * Ra(i, j2) + b[j2] * Ra(i, j1);
      if (dist - ra - rb > margin * std::sqrt(len2)) return true;
    }
  }
  return false;
}

/// One shape placed in W, as libccd sees it through its support function.
struct SupportShape {
  const CollisionBody* body;
  Eigen::Matrix3d R;  // R_WG
  Eigen::Vector3d p;  // p_WG
  int* seed;          // warm start of the hull walk
  /// When set, the first query is answered along first_dir_W instead of the direction asked:
  /// libccd's GJK starts along a fixed axis, so that each pair's hill climb first ran to the
  /// extreme vertex along x and back. Any point of the shape is a valid first point of GJK;
  /// only the later queries must be extreme along their direction.
  mutable bool first_query_warm = false;
  Eigen::Vector3d first_dir_W = Eigen::Vector3d::Zero();
  /// The shape's extreme point along dir_W (in W): the support function of our GJK and EPA.
  Eigen::Vector3d operator()(const Eigen::Vector3d& dir_W) const;
};

/// libccd support function (same conventions as FCL's supportBox/Cyl/Cap/Sphere/Convex).
void support(const void* obj, const ccd_vec3_t* dir_W, ccd_vec3_t* out) {
  const SupportShape& s = *static_cast<const SupportShape*>(obj);
  Eigen::Vector3d dir(dir_W->v[0], dir_W->v[1], dir_W->v[2]);
  if (s.first_query_warm) {
    s.first_query_warm = false;
    dir = s.first_dir_W;
  }
  const Eigen::Vector3d d = s.R.transpose() * dir;
  const ShapeSpec& shape = s.body->shape;
  Eigen::Vector3d x;
  switch (shape.type) {
    case ShapeType::kConvex: {
      const HullGraph& g = *s.body->hull_graph;
      *s.seed = extremeVertex(g, d, *s.seed);
      x = g.vertices[*s.seed];
      break;
    }
    case ShapeType::kBox:  // always a corner (faces' interior points make EPA degenerate)
      x = Eigen::Vector3d(d.x() >= 0 ? 0.5 : -0.5, d.y() >= 0 ? 0.5 : -0.5, d.z() >= 0 ? 0.5 : -0.5)
              .cwiseProduct(shape.box_size);
      break;
    case ShapeType::kSphere: {
      const double n = d.norm();
      x = n > 0 ? Eigen::Vector3d(shape.radius / n * d) : Eigen::Vector3d(shape.radius, 0, 0);
      break;
    }
    case ShapeType::kCylinder: {
      const double r = std::hypot(d.x(), d.y()), h = 0.5 * shape.length;
      const double z = d.z() > 0 ? h : (d.z() < 0 ? -h : 0.0);
      x = r > 1e-16 ? Eigen::Vector3d(shape.radius / r * d.x(), shape.radius / r * d.y(), z) : Eigen::Vector3d(0, 0, z);
      break;
    }
    case ShapeType::kCapsule: {
      const double n = d.norm();
      x = (n > 0 ? Eigen::Vector3d(shape.radius / n * d) : Eigen::Vector3d::Zero()) +
          Eigen::Vector3d(0, 0, d.z() > 0 ? 0.5 * shape.length : -0.5 * shape.length);
      break;
    }
  }
  const Eigen::Vector3d w = s.R * x + s.p;
  out->v[0] = w.x(), out->v[1] = w.y(), out->v[2] = w.z();
}

Eigen::Vector3d SupportShape::operator()(const Eigen::Vector3d& dir_W) const {
  ccd_vec3_t dir, out;
  dir.v[0] = dir_W.x(), dir.v[1] = dir_W.y(), dir.v[2] = dir_W.z();
  support(this, &dir, &out);
  return {out.v[0], out.v[1], out.v[2]};
}

/// libccd's GJK can stop far from the optimum (gjk_distance.hpp): its answer d, with witness
/// points p1, p2 and n = (p1 - p2) / d, is only an upper bound. The plane bound
/// min_{x in 1} n.x - max_{y in 2} n.y is a lower one; when the two are more than
/// certify_tolerance apart, the certified GJK recomputes the distance from libccd's direction.
/// Returns false when that GJK finds the shapes overlapping (libccd called a penetration
/// "0.1 um apart", with a plane bound of -0.24 m, on iCub's hulls): the caller runs the EPA.
bool certifySeparation(const SupportShape& s1, const SupportShape& s2, CollisionData& cdata, double& d,
                       PairDistance& out) {
  const Eigen::Vector3d diff = out.p_W1 - out.p_W2;
  if (!(diff.norm() > 0.0)) return true;
  const Eigen::Vector3d n = diff.normalized();
  const double lower = n.dot(s1(-n)) - n.dot(s2(n));
  if (d - lower <= cdata.certify_tolerance) return true;
  const detail::GjkResult g = detail::gjkDistance(s1, s2, n, 0.1 * cdata.certify_tolerance);
  if (g.separated) {
    // Certified: the true distance lies in [g.distance - g.gap, g.distance], and the plane
    // bound along its own normal holds. It replaces libccd's answer even when 1e-10 above it:
    // on iCub's l_hip_1 - r_hip_1 libccd's distance was right to 1e-10 but its normal tilted,
    // its plane bound 4.8 um low, and keeping libccd's answer (before: only a smaller distance
    // replaced it) fell to that loose bound.
    ++cdata.num_recomputed;
    d = g.distance;
    out.p_W1 = g.p1;
    out.p_W2 = g.p2;
    return true;
  }
  if (g.overlap) {
    ++cdata.num_recomputed;
    return false;
  }
  // Not certified either (no convergence): the plane bound is a distance that the shapes
  // certainly keep; with libccd's witness points and normal (the Jacobian's direction).
  ++cdata.num_uncertified;
  d = std::max(0.0, std::min(d, lower));
  return true;
}

/// The shapes overlap (libccd's GJK found the origin in A - B): our GJK's tetrahedron around the
/// origin, then EPA, both certified. d = -depth, witness points the deepest points (p1 - p2 =
/// depth n). Returns true when it set out.n_W itself: an uncertified depth is the overlap along
/// a direction (an upper bound, conservative for the damper), whose support points are not
/// aligned with it. Touching within tolerance (no tetrahedron): d = 0, the caller's normal.
bool penetration(const SupportShape& s1, const SupportShape& s2, CollisionData& cdata, double& d,
                 PairDistance& out) {
  const Eigen::Vector3d c = s1.p - s2.p;
  const double tol = 0.1 * cdata.certify_tolerance;
  const Eigen::Vector3d dir0 = c.norm() > 0 ? Eigen::Vector3d(c) : Eigen::Vector3d::UnitX();
  const detail::GjkResult g = detail::gjkDistance(s1, s2, dir0, tol);
  if (g.separated) {  // libccd called it an overlap; certified apart (grazing contact)
    d = g.distance;
    out.p_W1 = g.p1;
    out.p_W2 = g.p2;
    return false;
  }
  detail::GjkVertex tetrahedron[4] = {g.simplex[0], g.simplex[1], g.simplex[2], g.simplex[3]};
  int ns = g.simplex_size;
  if (ns < 4 && !detail::completeTetrahedron(s1, s2, tetrahedron, ns, tol)) {
    d = 0.0;  // A - B is flat around the origin: the shapes touch
    return false;
  }
  const detail::EpaResult e = detail::epaPenetration(s1, s2, tetrahedron, tol);
  if (!e.certified) ++cdata.num_uncertified;
  d = -e.depth;
  out.p_W1 = e.p1;
  out.p_W2 = e.p2;
  out.n_W = -e.n;  // from 2 to 1: A leaves B along -n
  return true;
}

}  // namespace

CollisionData::CollisionData(const Model& model, const CollisionModel& collision)
    : X_WG(collision.bodies.size(), Eigen::Isometry3d::Identity()),
      p_WS(collision.bodies.size(), Eigen::Vector3d::Zero()),
      R_WB(collision.bodies.size(), Eigen::Matrix3d::Identity()),
      p_WB(collision.bodies.size(), Eigen::Vector3d::Zero()),
      distances(collision.pairs.size()),
      support_seed(collision.bodies.size(), 0) {
  for (auto& d : distances) d.J_d = Eigen::RowVectorXd::Zero(model.nv);
  size_t max_vertices = 8;  // a box's corners
  for (const CollisionBody& b : collision.bodies)
    if (b.hull_graph) max_vertices = std::max(max_vertices, b.hull_graph->vertices.size());
  plane_candidates.reserve(max_vertices);
  hull_walk.reserve(max_vertices);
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
    cdata.R_WB[i].noalias() = cdata.X_WG[i].linear() * b.X_GB.linear();
    cdata.p_WB[i] = cdata.X_WG[i] * b.X_GB.translation();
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
  out.vertex1 = out.vertex2 = 0;
  if (round1 && round2) {
    const double h1 = b1.shape.type == ShapeType::kCapsule ? 0.5 * b1.shape.length : 0.0;
    const double h2 = b2.shape.type == ShapeType::kCapsule ? 0.5 * b2.shape.length : 0.0;
    out.distance = detail::capsuleDistance(cdata.X_WG[i1], b1.shape.radius, h1, cdata.X_WG[i2], b2.shape.radius,
                                           h2, out.p_W1, out.p_W2, out.n_W);
  } else {
    double d = 0.0;
    bool n_set = false;  // penetration() set out.n_W (EPA's normal, or its bound's direction)
    if (cdata.use_fcl_distance) {
      cdata.result.clear();
      d = fcl::distance(b1.geometry.get(), fcl::Transform3d(cdata.X_WG[i1].matrix()), b2.geometry.get(),
                        fcl::Transform3d(cdata.X_WG[i2].matrix()), cdata.request, cdata.result);
      out.p_W1 = cdata.result.nearest_points[0];
      out.p_W2 = cdata.result.nearest_points[1];
    } else {
      SupportShape s1{&b1, cdata.X_WG[i1].linear(), cdata.X_WG[i1].translation(), &cdata.support_seed[i1]};
      SupportShape s2{&b2, cdata.X_WG[i2].linear(), cdata.X_WG[i2].translation(), &cdata.support_seed[i2]};
      // GJK's first point on the line between the bounding spheres' centres c (from 2 to 1):
      // body 1 along -c, body 2 along c, the side of the closest points. From the configuration
      // only (not from the last pass): the witness points, not unique between parallel faces,
      // stay a function of the state.
      const Eigen::Vector3d c = cdata.p_WS[i1] - cdata.p_WS[i2];
      if (c.squaredNorm() > 0) {
        s1.first_query_warm = s2.first_query_warm = true;
        s1.first_dir_W = -c;
        s2.first_dir_W = c;
      }
      // FCL's GJKSolver_libccd defaults: 1000 iterations; tolerance as fcl::distance would use.
      // libccd's GJK only (GJKDistance: -1 when the shapes overlap); its EPA, behind
      // GJKSignedDistance, can abort the process (epa_penetration.hpp): overlaps go to ours.
      fcl::detail::GJKDistance<double>(&s1, &support, &s2, &support, 1000, cdata.request.distance_tolerance, &d,
                                       &out.p_W1, &out.p_W2);
      if (!(d > 0.0 && certifySeparation(s1, s2, cdata, d, out))) n_set = penetration(s1, s2, cdata, d, out);
      out.vertex1 = *s1.seed;
      out.vertex2 = *s2.seed;
    }
    out.distance = d;
    const Eigen::Vector3d diff = out.p_W1 - out.p_W2;
    if (!n_set && std::abs(d) > 1e-9 && diff.norm() > 1e-12) {
      out.n_W = (diff / d).normalized();  // from 2 to 1, both apart (d > 0) and in penetration (d < 0)
    } else if (!n_set) {  // touching: fall back to the line between the bounding-sphere centres
      const Eigen::Vector3d c = cdata.p_WS[i1] - cdata.p_WS[i2];
      out.n_W = c.norm() > 1e-12 ? Eigen::Vector3d(c.normalized()) : Eigen::Vector3d::UnitZ();
    }
  }
  out.J_d.setZero();
  addPointJacobianAlong(model, data, b1.joint, out.p_W1, out.n_W, 1.0, out.J_d);
  addPointJacobianAlong(model, data, b2.joint, out.p_W2, out.n_W, -1.0, out.J_d);
}

bool passesBroadPhase(const CollisionModel& collision, const CollisionData& cdata, int pair, double margin) {
  const int i1 = collision.pairs[pair].first, i2 = collision.pairs[pair].second;
  const CollisionBody& b1 = collision.bodies[i1];
  const CollisionBody& b2 = collision.bodies[i2];
  // Bounding spheres farther apart than the margin.
  const double gap = (cdata.p_WS[i1] - cdata.p_WS[i2]).norm() - b1.bounding_radius - b2.bounding_radius;
  if (gap > margin) return false;
  return !boxesFartherThan(cdata.R_WB[i1], cdata.p_WB[i1], b1.box_half, cdata.R_WB[i2], cdata.p_WB[i2],
                           b2.box_half, margin);
}

int computeDistances(const Model& model, const Data& data, const CollisionModel& collision,
                     CollisionData& cdata, const DistanceOptions& options) {
  updateGeometryPlacements(data, collision, cdata);
  cdata.num_active = 0;
  cdata.num_narrow_phase = 0;
  const int np = static_cast<int>(collision.pairs.size());
  for (int k = 0; k < np; ++k) {
    if (!passesBroadPhase(collision, cdata, k, options.margin)) continue;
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

namespace {

/// Number of vertices of a polytope body (hull or box; 0 for round shapes) and vertex i in W.
int vertexCount(const CollisionBody& b) {
  if (b.shape.type == ShapeType::kConvex && b.hull_graph) return static_cast<int>(b.hull_graph->vertices.size());
  return b.shape.type == ShapeType::kBox ? 8 : 0;
}

/// Vertex i of a polytope body in its frame G.
Eigen::Vector3d vertexG(const CollisionBody& b, int i) {
  if (b.shape.type == ShapeType::kConvex) return b.hull_graph->vertices[static_cast<size_t>(i)];
  const Eigen::Vector3d c((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
  return c.cwiseProduct(b.shape.box_size);
}

Eigen::Vector3d vertexW(const CollisionBody& b, const Eigen::Isometry3d& X_WG, int i) { return X_WG * vertexG(b, i); }

/// The plane m.x = m.p seen from b's frame: m.(X_WG v) - m.p = m_G.v - h for a vertex v in G, one
/// dot per vertex instead of a transform (the vertex scans below are most of the plane rows'
/// cost: TALOS's hulls have 100-360 vertices).
struct PlaneInG {
  Eigen::Vector3d m_G;
  double h;
  PlaneInG(const Eigen::Isometry3d& X_WG, const Eigen::Vector3d& m, const Eigen::Vector3d& p)
      : m_G(X_WG.linear().transpose() * m), h(m.dot(p - X_WG.translation())) {}
  double offset(const Eigen::Vector3d& v_G) const { return m_G.dot(v_G) - h; }
};

/// b's closest feature: its vertices within tol of the plane through p with normal m (b on the
/// side m.x >= m.p). size: 1 vertex, 2 edge, 3 or more face (1 for a round body); extent: the
/// farthest of them from p. A hull's are found by walking up from its lowest vertex
/// (hull_walk.hpp; `start`: where the descent to it begins), a box's by its 8 corners.
struct Feature {
  int size = 1;
  double extent = 0.0;
};
Feature closestFeature(const CollisionBody& b, const Eigen::Isometry3d& X_WG, const Eigen::Vector3d& m,
                       const Eigen::Vector3d& p, double tol, int start, HullWalk& walk) {
  const int nvtx = vertexCount(b);
  if (nvtx == 0) return {};
  const PlaneInG plane(X_WG, m, p);
  Feature f{0, 0.0};
  if (b.shape.type == ShapeType::kConvex) {
    walkHullUpwards(*b.hull_graph, plane.m_G, start, walk, [&](int i, double value) {
      if (value - plane.h > tol) return false;
      ++f.size;
      f.extent = std::max(f.extent, (vertexW(b, X_WG, i) - p).norm());
      return true;
    });
    f.size = std::max(f.size, 1);
    return f;
  }
  for (int i = 0; i < nvtx; ++i) {
    if (plane.offset(vertexG(b, i)) > tol) continue;
    ++f.size;
    f.extent = std::max(f.extent, (vertexW(b, X_WG, i) - p).norm());
  }
  f.size = std::max(f.size, 1);
  return f;
}

}  // namespace

int fillPlaneDamperRows(const Model& model, const Data& data, const CollisionModel& collision, CollisionData& cdata,
                        const DamperParams& params, const PlaneDamperOptions& options, Eigen::Ref<Eigen::MatrixXd> A,
                        Eigen::Ref<Eigen::VectorXd> lb, PlaneRowInfo* info) {
  const int capacity = static_cast<int>(std::min(A.rows(), lb.size()));
  int rows = 0;
  for (int k = 0; k < cdata.num_active && rows < capacity; ++k) {
    const PairDistance& d = cdata.distances[static_cast<size_t>(k)];
    if (d.distance > params.inclusion()) continue;
    const int i1 = collision.pairs[static_cast<size_t>(d.pair)].first;
    const int i2 = collision.pairs[static_cast<size_t>(d.pair)].second;
    const CollisionBody& b1 = collision.bodies[static_cast<size_t>(i1)];
    const CollisionBody& b2 = collision.bodies[static_cast<size_t>(i2)];
    const Eigen::Isometry3d& X1 = cdata.X_WG[static_cast<size_t>(i1)];
    const Eigen::Isometry3d& X2 = cdata.X_WG[static_cast<size_t>(i2)];
    // n points from body 2 to body 1: body 1 lies on n.x >= n.p1, body 2 on n.y <= n.p2.
    // The host carries the plane: the body with the higher-dimensional closest feature (a face
    // against an edge), or of two faces (edges) the larger one. The bound is tight to first order
    // when the guest's closest vertices lie over the host's feature; otherwise only conservative.
    const Feature f1 = closestFeature(b1, X1, d.n_W, d.p_W1, options.feature_tolerance,
                                      d.vertex1, cdata.hull_walk);
    const Feature f2 = closestFeature(b2, X2, -d.n_W, d.p_W2, options.feature_tolerance,
                                      d.vertex2, cdata.hull_walk);
    const int dim1 = std::min(f1.size, 3), dim2 = std::min(f2.size, 3);
    const bool host1 = dim1 != dim2 ? dim1 > dim2 : f1.extent >= f2.extent;
    const CollisionBody& guest = host1 ? b2 : b1;
    const Eigen::Isometry3d& Xg = host1 ? X2 : X1;
    const int nvtx = vertexCount(guest);
    if (nvtx == 0 || d.distance <= 0.0) {
      // Round guest (smooth distance), or in penetration (the supporting plane is not defined):
      // the witness row.
      A.row(rows) = d.J_d;
      lb[rows] = damperLowerBound(d, params);
      if (info) info[rows] = PlaneRowInfo{k, 0, -1};
      ++rows;
      continue;
    }
    // Gap of each guest vertex to the host's supporting plane, in the direction of the guest.
    const Eigen::Vector3d m = host1 ? Eigen::Vector3d(-d.n_W) : d.n_W;  // host -> guest
    const Eigen::Vector3d& p_host = host1 ? d.p_W1 : d.p_W2;
    auto& cand = cdata.plane_candidates;
    cand.clear();
    const PlaneInG plane(Xg, m, p_host);
    const int limit = std::min(options.max_rows_per_pair, capacity - rows);
    if (guest.shape.type == ShapeType::kConvex) {
      // The guest's vertices closest to the plane, in order, as many as the pair takes.
      walkHullUpwards(*guest.hull_graph, plane.m_G, host1 ? d.vertex2 : d.vertex1,
                      cdata.hull_walk, [&](int i, double value) {
                        const double g = value - plane.h;
                        if (g > params.inclusion() || static_cast<int>(cand.size()) >= limit) return false;
                        cand.emplace_back(g, i);
                        return true;
                      });
    } else {
      for (int i = 0; i < nvtx; ++i) {
        const double g = plane.offset(vertexG(guest, i));
        if (g <= params.inclusion()) cand.emplace_back(g, i);
      }
    }
    if (cand.empty()) {  // cannot happen beyond rounding (the witness vertex has g = d <= inclusion)
      A.row(rows) = d.J_d;
      lb[rows] = damperLowerBound(d, params);
      if (info) info[rows] = PlaneRowInfo{k, 0, -1};
      ++rows;
      continue;
    }
    const int take = std::min(static_cast<int>(cand.size()), limit);
    std::partial_sort(cand.begin(), cand.begin() + take, cand.end());  // a hull's come sorted
    for (int c = 0; c < take; ++c) {
      const Eigen::Vector3d y = vertexW(guest, Xg, cand[static_cast<size_t>(c)].second);
      // d/dt [n^T (p_host - y)] with the plane attached to the host: the host's point velocity at
      // y minus the guest's, along n (body 1 - body 2 with n from 2 to 1, as J_d).
      A.row(rows).setZero();
      addPointJacobianAlong(model, data, b1.joint, y, d.n_W, 1.0, A.row(rows));
      addPointJacobianAlong(model, data, b2.joint, y, d.n_W, -1.0, A.row(rows));
      lb[rows] = -params.xi * (cand[static_cast<size_t>(c)].first - params.d_s) / (params.d_i - params.d_s);
      if (info) info[rows] = PlaneRowInfo{k, host1 ? 2 : 1, cand[static_cast<size_t>(c)].second};
      ++rows;
    }
  }
  return rows;
}

int fillDamperRows(const CollisionData& cdata, const DamperParams& params, Eigen::Ref<Eigen::MatrixXd> A,
                   Eigen::Ref<Eigen::VectorXd> lb, PlaneRowInfo* info) {
  int rows = 0;
  for (int k = 0; k < cdata.num_active; ++k) {
    const PairDistance& d = cdata.distances[k];
    if (d.distance > params.inclusion()) continue;
    A.row(rows) = d.J_d;
    lb[rows] = damperLowerBound(d, params);
    if (info) info[rows] = PlaneRowInfo{k, 0, -1};
    ++rows;
  }
  return rows;
}

void writeDamperRowName(std::string& out, const CollisionModel& collision, const CollisionData& cdata,
                        const PlaneRowInfo& row) {
  const CollisionPair& pair = collision.pairs[static_cast<size_t>(cdata.distances[static_cast<size_t>(row.distance)].pair)];
  out.assign(collision.bodies[static_cast<size_t>(pair.first)].name);
  out += '|';
  out += collision.bodies[static_cast<size_t>(pair.second)].name;
  if (row.guest == 0) return;
  char buf[16];
  buf[0] = ':';
  buf[1] = static_cast<char>('0' + row.guest);
  buf[2] = 'v';
  const auto end = std::to_chars(buf + 3, buf + sizeof buf, row.vertex);
  out.append(buf, end.ptr);
}

}  // namespace hqp::geometry
