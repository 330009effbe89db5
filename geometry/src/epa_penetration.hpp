#pragma once
// Penetration depth of two overlapping convex shapes, given by their support functions: the
// expanding polytope algorithm (EPA, van den Bergen 2001) started from GJK's tetrahedron that
// contains the origin (gjk_distance.hpp). The polytope lies inside A - B, so the distance from
// the origin to its nearest face is a lower bound of the depth, and the support of A - B along
// that face's normal an upper one; it stops when the two are within the tolerance.
//
// Why it exists: FCL 0.7's libccd EPA (behind fcl::detail::GJKSignedDistance and fcl::distance)
// aborts the process on some configurations: Debian's libfcl keeps its assertions, and
// ComputeVisiblePatch's `isOutsidePolytopeFace` failed on Panda's primitive model (panda_link2
// against panda_hand_0 at randomConfiguration(seed 1147)). Here every degenerate case returns
// "not certified" and the caller takes a conservative bound instead.
//
// Fixed capacity (kMaxVertices, kMaxFaces): no heap allocation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "gjk_distance.hpp"

namespace hqp::geometry::detail {

struct EpaResult {
  bool certified = false;  ///< depth within tolerance of the true penetration depth
  double depth = 0.0;      ///< penetration depth (>= 0); when !certified, an upper bound
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  ///< A moves by -depth n to touch B
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero(), p2 = Eigen::Vector3d::Zero();  ///< deepest points, p1 - p2 = depth n
};

/// GJK can stop with the origin on its simplex's boundary (a vertex, segment or triangle of fewer
/// than 4 points: symmetric overlaps). Completes it to a tetrahedron with support points of A - B
/// in directions normal to it; the origin stays inside (on a face). False when A - B is flat
/// along every tried direction (the shapes only touch).
template <typename SupportA, typename SupportB>
bool completeTetrahedron(SupportA&& supportA, SupportB&& supportB, GjkVertex (&s)[4], int& ns, double tolerance) {
  auto support = [&](const Eigen::Vector3d& d, GjkVertex& x) { minkowskiSupport(supportA, supportB, d, x); };
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  if (ns == 1) {
    for (int k = 0; k < 6 && ns == 1; ++k) {
      support((k % 2 ? -1.0 : 1.0) * axes[k / 2], s[1]);
      if ((s[1].w - s[0].w).norm() > tolerance) ns = 2;
    }
    if (ns == 1) return false;
  }
  if (ns == 2) {
    const Eigen::Vector3d u = (s[1].w - s[0].w).normalized();
    int least = 0;  // the axis most orthogonal to u
    for (int k = 1; k < 3; ++k)
      if (std::abs(u[k]) < std::abs(u[least])) least = k;
    const Eigen::Vector3d e1 = u.cross(axes[least]).normalized(), e2 = u.cross(e1);
    for (int k = 0; k < 6 && ns == 2; ++k) {  // around u, every 60 degrees
      const double t = k * (M_PI / 3.0);
      support(std::cos(t) * e1 + std::sin(t) * e2, s[2]);
      if ((s[2].w - s[0].w).cross(u).norm() > tolerance) ns = 3;
    }
    if (ns == 2) return false;
  }
  if (ns == 3) {
    const Eigen::Vector3d n = (s[1].w - s[0].w).cross(s[2].w - s[0].w).normalized();
    support(n, s[3]);
    if (std::abs(n.dot(s[3].w - s[0].w)) <= tolerance) support(-n, s[3]);
    if (std::abs(n.dot(s[3].w - s[0].w)) <= tolerance) return false;
    ns = 4;
  }
  return ns == 4;
}

/// supportA / supportB as for gjkDistance; tetrahedron: GJK's last simplex (4 vertices, the
/// origin inside, completed by completeTetrahedron). tolerance: absolute, metres.
template <typename SupportA, typename SupportB>
EpaResult epaPenetration(SupportA&& supportA, SupportB&& supportB, const GjkVertex (&tetrahedron)[4],
                         double tolerance, int max_iterations = 64) {
  constexpr int kMaxVertices = 4 + 64;
  constexpr int kMaxFaces = 4 + 2 * 64 + 8;
  constexpr int kMaxEdges = 3 * kMaxFaces;
  struct Face {
    int v[3];
    Eigen::Vector3d n;  // outward unit normal
    double dist;        // n . w_v0 (distance of its plane from the origin)
    bool alive;
  };
  GjkVertex vtx[kMaxVertices];
  Face face[kMaxFaces];
  int nv = 0, nf = 0;
  EpaResult out;
  auto support = [&](const Eigen::Vector3d& d, GjkVertex& x) { minkowskiSupport(supportA, supportB, d, x); };
  // The upper bound along the unit direction d (the overlap of A and B along d), with its
  // support points as the deepest points: what the caller uses when EPA cannot certify.
  auto bound = [&](const Eigen::Vector3d& d) {
    GjkVertex x;
    support(d, x);
    out.certified = false;
    out.depth = std::max(0.0, d.dot(x.w));
    out.n = d;
    out.p1 = x.a;
    out.p2 = x.b;
    return out;
  };
  auto makeFace = [&](int i, int j, int k) {
    if (nf >= kMaxFaces) return false;
    const Eigen::Vector3d& a = vtx[i].w;
    Eigen::Vector3d n = (vtx[j].w - a).cross(vtx[k].w - a);
    const double len = n.norm();
    if (!(len > 1e-14)) return false;  // sliver: rounding decides its side
    n /= len;
    const double dist = n.dot(a);
    if (dist < -tolerance) return false;  // the origin outside: the polytope is not convex as built
    face[nf++] = Face{{i, j, k}, n, std::max(dist, 0.0), true};
    return true;
  };
  for (int i = 0; i < 4; ++i) vtx[nv++] = tetrahedron[i];
  // Orient the tetrahedron: faces (0,1,2), (0,3,1), (0,2,3), (1,3,2) are outward when vertex 3
  // lies below face (0,1,2).
  if ((vtx[1].w - vtx[0].w).cross(vtx[2].w - vtx[0].w).dot(vtx[3].w - vtx[0].w) > 0) std::swap(vtx[1], vtx[2]);
  const Eigen::Vector3d centre = 0.25 * (vtx[0].w + vtx[1].w + vtx[2].w + vtx[3].w);
  if (!(makeFace(0, 1, 2) && makeFace(0, 3, 1) && makeFace(0, 2, 3) && makeFace(1, 3, 2))) {
    const double cn = centre.norm();
    return bound(cn > 1e-12 ? Eigen::Vector3d(-centre / cn) : Eigen::Vector3d::UnitZ());
  }
  int edge[kMaxEdges][2];
  for (int it = 0; it < max_iterations; ++it) {
    int best = -1;
    for (int f = 0; f < nf; ++f)
      if (face[f].alive && (best < 0 || face[f].dist < face[best].dist)) best = f;
    if (best < 0) break;
    const Face F = face[best];
    GjkVertex x;
    support(F.n, x);
    const double upper = F.n.dot(x.w);
    if (upper - F.dist <= tolerance || nv >= kMaxVertices) {
      if (upper - F.dist > tolerance) return bound(F.n);  // out of room: the upper bound
      // The origin's projection on the face, dist n, in barycentric coordinates of its vertices.
      const Eigen::Vector3d& A = vtx[F.v[0]].w;
      const Eigen::Vector3d& B = vtx[F.v[1]].w;
      const Eigen::Vector3d& C = vtx[F.v[2]].w;
      const Eigen::Vector3d p = F.dist * F.n;
      const Eigen::Vector3d n = (B - A).cross(C - A);
      const double n2 = n.squaredNorm();
      const double l1 = (C - p).cross(A - p).dot(n) / n2;  // weight of B
      const double l2 = (A - p).cross(B - p).dot(n) / n2;  // weight of C
      const double l0 = 1.0 - l1 - l2;
      out.certified = true;
      out.depth = F.dist;
      out.n = F.n;
      out.p1 = l0 * vtx[F.v[0]].a + l1 * vtx[F.v[1]].a + l2 * vtx[F.v[2]].a;
      out.p2 = l0 * vtx[F.v[0]].b + l1 * vtx[F.v[1]].b + l2 * vtx[F.v[2]].b;
      return out;
    }
    // Faces seen from x go, found by a flood from the nearest face across shared edges: where
    // faces are nearly coplanar, rounding can also call a face seen that touches the region at
    // one vertex only, and removing it would leave two holes (measured on TALOS's leg hulls).
    // The region's boundary edges (the horizon, one loop) are joined to x.
    const int xi = nv;
    vtx[nv++] = x;
    auto seen = [&](int f) { return face[f].n.dot(x.w - vtx[face[f].v[0]].w) > 0.0; };
    int ne = 0, stack_size = 0;
    int stack[kMaxFaces];
    face[best].alive = false;
    stack[stack_size++] = best;
    while (stack_size > 0) {
      const int f = stack[--stack_size];
      for (int k = 0; k < 3; ++k) {
        const int a = face[f].v[k], b = face[f].v[(k + 1) % 3];
        int g = -1;  // the neighbour across edge a -> b holds b -> a
        for (int h = 0; h < nf && g < 0; ++h) {
          if (h == f) continue;
          for (int j = 0; j < 3; ++j)
            if (face[h].v[j] == b && face[h].v[(j + 1) % 3] == a) g = h;
        }
        if (g < 0) return bound(F.n);  // not a closed surface: should not happen
        if (!face[g].alive) continue;  // removed already (or being removed): an inner edge
        if (seen(g)) {
          face[g].alive = false;
          stack[stack_size++] = g;
          continue;
        }
        if (ne >= kMaxEdges) return bound(F.n);
        edge[ne][0] = a;
        edge[ne][1] = b;
        ++ne;
      }
    }
    // Compact the face list, then close the hole.
    int kept = 0;
    for (int f = 0; f < nf; ++f)
      if (face[f].alive) face[kept++] = face[f];
    nf = kept;
    for (int e = 0; e < ne; ++e)
      if (!makeFace(edge[e][0], edge[e][1], xi)) return bound(F.n);
  }
  // Iterations exhausted: the upper bound along the nearest face's normal.
  int best = -1;
  for (int f = 0; f < nf; ++f)
    if (face[f].alive && (best < 0 || face[f].dist < face[best].dist)) best = f;
  return bound(best >= 0 ? face[best].n : Eigen::Vector3d::UnitZ());
}

}  // namespace hqp::geometry::detail
