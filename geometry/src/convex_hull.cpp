// Incremental 3-D convex hull. Each new point removes the faces it sees and is joined to the
// horizon (the directed edges of visible faces whose reverse edge is not visible). Points are
// inserted in a fixed pseudo-random order, so the expected cost is about O(n h) for h faces.
#include "hqp/geometry/convex_hull.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace hqp::geometry {
namespace {

struct Face {
  std::array<int, 3> v;
  Eigen::Vector3d n;  // outward unit normal
  double offset;      // n . x = offset on the plane
};

class HullBuilder {
 public:
  HullBuilder(const std::vector<Eigen::Vector3d>& p, double eps) : p_(p), eps_(eps) {}

  bool addFace(int a, int b, int c) {
    Eigen::Vector3d n = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
    const double norm = n.norm();
    if (norm <= 0.0) return false;
    n /= norm;
    faces_.push_back({{a, b, c}, n, n.dot(p_[a])});
    return true;
  }

  void orientAway(const Eigen::Vector3d& interior) {
    for (Face& f : faces_) {
      if (f.n.dot(interior) > f.offset) {
        std::swap(f.v[1], f.v[2]);
        f.n = -f.n;
        f.offset = -f.offset;
      }
    }
  }

  void insert(int i) {
    const Eigen::Vector3d& x = p_[i];
    visible_.clear();
    for (int f = 0; f < static_cast<int>(faces_.size()); ++f)
      if (faces_[f].n.dot(x) - faces_[f].offset > eps_) visible_.push_back(f);
    if (visible_.empty()) return;
    edges_.clear();
    for (int f : visible_)
      for (int k = 0; k < 3; ++k) edges_.push_back({faces_[f].v[k], faces_[f].v[(k + 1) % 3]});
    std::sort(edges_.begin(), edges_.end());
    horizon_.clear();
    for (const auto& e : edges_)
      if (!std::binary_search(edges_.begin(), edges_.end(), std::make_pair(e.second, e.first)))
        horizon_.push_back(e);
    // Remove visible faces (descending indices, swap with last).
    for (auto it = visible_.rbegin(); it != visible_.rend(); ++it) {
      faces_[*it] = faces_.back();
      faces_.pop_back();
    }
    for (const auto& e : horizon_) addFace(e.first, e.second, i);
  }

  const std::vector<Face>& faces() const { return faces_; }

 private:
  const std::vector<Eigen::Vector3d>& p_;
  double eps_;
  std::vector<Face> faces_;
  std::vector<int> visible_;
  std::vector<std::pair<int, int>> edges_, horizon_;
};

}  // namespace

ConvexHull computeConvexHull(const std::vector<Eigen::Vector3d>& points) {
  const int n = static_cast<int>(points.size());
  if (n < 4) throw std::invalid_argument("convex hull needs at least 4 points");
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const auto& x : points) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double size = (hi - lo).norm();
  const double eps = 1e-9 * std::max(size, 1e-12);
  // Initial tetrahedron: two far points, the farthest from their line, the farthest from the plane.
  int i0 = 0, i1 = 0;
  for (int i = 0; i < n; ++i) {
    if (points[i].x() < points[i0].x()) i0 = i;
    if (points[i].x() > points[i1].x()) i1 = i;
  }
  if ((points[i1] - points[i0]).norm() < 1e-6 * size) {
    for (int i = 0; i < n; ++i)
      if ((points[i] - points[i0]).norm() > (points[i1] - points[i0]).norm()) i1 = i;
  }
  const Eigen::Vector3d u = (points[i1] - points[i0]).normalized();
  int i2 = -1;
  double best = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = (points[i] - points[i0]).cross(u).norm();
    if (d > best) best = d, i2 = i;
  }
  if (i2 < 0 || best < 1e-6 * size) throw std::invalid_argument("convex hull: points are collinear");
  const Eigen::Vector3d nrm = (points[i1] - points[i0]).cross(points[i2] - points[i0]).normalized();
  int i3 = -1;
  best = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = std::abs(nrm.dot(points[i] - points[i0]));
    if (d > best) best = d, i3 = i;
  }
  if (i3 < 0 || best < 1e-6 * size) throw std::invalid_argument("convex hull: points are coplanar");

  HullBuilder hull(points, eps);
  hull.addFace(i0, i1, i2);
  hull.addFace(i0, i1, i3);
  hull.addFace(i0, i2, i3);
  hull.addFace(i1, i2, i3);
  hull.orientAway((points[i0] + points[i1] + points[i2] + points[i3]) / 4.0);

  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(12345u));
  for (int i : order)
    if (i != i0 && i != i1 && i != i2 && i != i3) hull.insert(i);

  ConvexHull out;
  std::vector<int> remap(n, -1);
  for (const Face& f : hull.faces()) {
    std::array<int, 3> t;
    for (int k = 0; k < 3; ++k) {
      int& r = remap[f.v[k]];
      if (r < 0) {
        r = static_cast<int>(out.vertices.size());
        out.vertices.push_back(points[f.v[k]]);
      }
      t[k] = r;
    }
    out.triangles.push_back(t);
  }
  return out;
}

namespace {

Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct Plane {
  Eigen::Vector3d n;
  double h;  // n . x <= h
};

/// Vertices of the intersection of half-spaces n . x <= h that all contain `interior` strictly,
/// by duality: the facets of conv{n_i / (h_i - n_i . c)} are the vertices of the intersection.
std::vector<Eigen::Vector3d> intersectHalfspaces(const std::vector<Plane>& planes, const Eigen::Vector3d& c,
                                                 double merge_tol) {
  std::vector<Eigen::Vector3d> dual;
  dual.reserve(planes.size());
  for (const Plane& pl : planes) dual.push_back(pl.n / (pl.h - pl.n.dot(c)));
  const ConvexHull dh = computeConvexHull(dual);
  std::vector<Eigen::Vector3d> out;
  for (const auto& t : dh.triangles) {
    const Eigen::Vector3d& y0 = dh.vertices[t[0]];
    Eigen::Vector3d a = (dh.vertices[t[1]] - y0).cross(dh.vertices[t[2]] - y0);
    const double norm = a.norm();
    if (norm <= 0.0) continue;
    a /= norm;
    const double b = a.dot(y0);
    if (b <= 0.0) continue;  // cannot happen with c strictly inside
    const Eigen::Vector3d x = c + a / b;
    bool dup = false;  // a vertex where more than 3 planes meet appears once per dual triangle
    for (const auto& v : out)
      if ((v - x).squaredNorm() < merge_tol * merge_tol) { dup = true; break; }
    if (!dup) out.push_back(x);
  }
  return out;
}

}  // namespace

double distanceToHull(const ConvexHull& hull, const Eigen::Vector3d& p) {
  bool inside = true;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d &a = hull.vertices[t[0]], &b = hull.vertices[t[1]], &c = hull.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.dot(p - a) > 0.0) inside = false;
    best = std::min(best, (closestOnTriangle(p, a, b, c) - p).squaredNorm());
  }
  return inside ? 0.0 : std::sqrt(best);
}

ConvexHull simplifyConvexHull(const ConvexHull& hull, double tolerance, int max_planes, double* inflation) {
  if (inflation) *inflation = 0.0;
  if (tolerance <= 0.0 || hull.vertices.size() <= 8) return hull;
  const auto& V = hull.vertices;
  std::vector<Plane> faces;  // the hull's own face planes
  for (const auto& t : hull.triangles) {
    Eigen::Vector3d n = (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]);
    if (n.norm() <= 0.0) continue;
    n.normalize();
    faces.push_back({n, n.dot(V[t[0]])});
  }
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& v : V) c += v;
  c /= static_cast<double>(V.size());
  Eigen::Vector3d lo = V[0], hi = V[0];
  for (const auto& v : V) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double size = (hi - lo).norm();
  const auto support = [&](const Eigen::Vector3d& n) {
    double h = -std::numeric_limits<double>::infinity();
    for (const auto& v : V) h = std::max(h, n.dot(v));
    return h;
  };
  std::vector<Plane> planes;
  const auto addPlane = [&](const Eigen::Vector3d& n) {
    for (const Plane& p : planes)
      if (p.n.dot(n) > 1.0 - 1e-12) return false;
    // Supporting plane, pushed out by a hair so that the hull's vertices stay inside.
    planes.push_back({n, support(n) + 1e-12 * size});
    return true;
  };
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) addPlane(Eigen::Vector3d(x, y, z).normalized());
  std::vector<Eigen::Vector3d> P;
  std::vector<std::pair<double, int>> worst;  // (violation, face) per vertex of P
  std::vector<int> order;
  while (true) {
    P = intersectHalfspaces(planes, c, 1e-9 * size);
    worst.assign(P.size(), {0.0, -1});
    for (size_t i = 0; i < P.size(); ++i)
      for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
        const double viol = faces[f].n.dot(P[i]) - faces[f].h;
        if (viol > worst[i].first) worst[i] = {viol, f};
      }
    order.clear();
    for (size_t i = 0; i < P.size(); ++i)
      if (worst[i].first > tolerance) order.push_back(static_cast<int>(i));
    if (order.empty() || static_cast<int>(planes.size()) >= max_planes) break;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return worst[a].first > worst[b].first; });
    // Batch: cut off every violating vertex, worst first, skipping those that a plane added in
    // this round already cuts off.
    const size_t first_new = planes.size();
    for (int i : order) {
      bool cut = false;
      for (size_t k = first_new; k < planes.size() && !cut; ++k) cut = planes[k].n.dot(P[i]) > planes[k].h;
      if (cut) continue;
      if (static_cast<int>(planes.size()) >= max_planes) break;
      addPlane(faces[worst[i].second].n);
    }
    if (planes.size() == first_new) break;
  }
  ConvexHull out = computeConvexHull(P);
  if (inflation)
    for (const auto& v : out.vertices) *inflation = std::max(*inflation, distanceToHull(hull, v));
  return out;
}

}  // namespace hqp::geometry
