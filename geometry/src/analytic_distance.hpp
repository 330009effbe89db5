#pragma once
// Closed-form signed distance between spheres and capsules (a sphere is a capsule of zero
// length). FCL's libccd GJK converges on curved shapes only to ~1e-4 m in the witness points,
// which spoils the distance Jacobian; these pairs are exact here.
#include <Eigen/Geometry>
#include <algorithm>

namespace hqp::geometry::detail {

/// Closest points s*d1 + p0 and t*d2 + q0 of two segments (s, t in [0, 1]).
inline void closestSegmentPoints(const Eigen::Vector3d& p0, const Eigen::Vector3d& d1, const Eigen::Vector3d& q0,
                                 const Eigen::Vector3d& d2, double& s, double& t) {
  const Eigen::Vector3d r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  if (a < 1e-18 && e < 1e-18) { s = t = 0.0; return; }
  if (a < 1e-18) { s = 0.0; t = std::clamp(f / e, 0.0, 1.0); return; }
  const double c = d1.dot(r);
  if (e < 1e-18) { t = 0.0; s = std::clamp(-c / a, 0.0, 1.0); return; }
  const double b = d1.dot(d2), denom = a * e - b * b;
  s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  t = (b * s + f) / e;
  if (t < 0.0) { t = 0.0; s = std::clamp(-c / a, 0.0, 1.0); }
  else if (t > 1.0) { t = 1.0; s = std::clamp((b - c) / a, 0.0, 1.0); }
}

/// Signed distance between capsules (radius r, half length h along z of their frame X_W*).
/// Returns d; p1, p2 witness points, n unit normal from 2 to 1 (all in W).
inline double capsuleDistance(const Eigen::Isometry3d& X_W1, double r1, double h1, const Eigen::Isometry3d& X_W2,
                              double r2, double h2, Eigen::Vector3d& p1, Eigen::Vector3d& p2, Eigen::Vector3d& n) {
  const Eigen::Vector3d a1 = X_W1.linear().col(2), a2 = X_W2.linear().col(2);
  const Eigen::Vector3d p0 = X_W1.translation() - h1 * a1, q0 = X_W2.translation() - h2 * a2;
  const Eigen::Vector3d d1 = 2.0 * h1 * a1, d2 = 2.0 * h2 * a2;
  double s, t;
  closestSegmentPoints(p0, d1, q0, d2, s, t);
  const Eigen::Vector3d c1 = p0 + s * d1, c2 = q0 + t * d2, diff = c1 - c2;
  const double dist = diff.norm();
  if (dist > 1e-12) {
    n = diff / dist;
  } else {  // axes intersect: any direction normal to both
    Eigen::Vector3d c = a1.cross(a2);
    if (c.norm() < 1e-9) c = a1.unitOrthogonal();
    n = c.normalized();
  }
  p1 = c1 - r1 * n;
  p2 = c2 + r2 * n;
  return dist - r1 - r2;
}

}  // namespace hqp::geometry::detail
