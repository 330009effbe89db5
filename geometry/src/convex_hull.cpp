// Incremental 3-D convex hull. Each new point removes the faces it sees and is joined to the
// horizon (the directed edges of visible faces whose reverse edge is not visible). Points are
// inserted in a fixed pseudo-random order, so the expected cost is about O(n h) for h faces.
#include "hqp/geometry/convex_hull.hpp"

#include <Eigen/Geometry>
#include <algorithm>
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

}  // namespace hqp::geometry
