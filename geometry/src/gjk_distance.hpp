#pragma once
// Distance between two separated convex shapes given by their support functions, with a
// certificate: GJK (Gilbert, Johnson & Keerthi 1988) on the Minkowski difference A - B, stopped
// only when the duality gap ||v|| - v.w/||v|| (v the current closest point of the simplex to the
// origin, w the support point of A - B along -v) is below the tolerance. The closest point of a
// simplex is taken over all of its faces (at most 15 for a tetrahedron), the smallest one whose
// barycentric coordinates are all positive: no Voronoi-region tests, so no case that rounding
// can send the wrong way.
//
// Why it exists: FCL 0.7's libccd GJK (fcl::detail::GJKSignedDistance, also behind
// fcl::distance) can stop far from the optimum. Measured on TALOS at half_sitting:
// leg_left_5_link | leg_right_5_link, 67.8 mm from libccd (and from fcl::distance), while two
// hull vertices are 46.6 mm apart. A distance that is too large weakens a collision damper; the
// caller checks libccd's answer with the separating-plane bound and calls this when it fails.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <limits>
#include <algorithm>
#include <cmath>

namespace hqp::geometry::detail {

/// A point w = a - b of the Minkowski difference A - B, with its support points a on A, b on B.
struct GjkVertex {
  Eigen::Vector3d w, a, b;
};

/// The point of A - B extreme along d: a on A extreme along d, b on B extreme along -d.
template <typename SupportA, typename SupportB>
void minkowskiSupport(SupportA&& supportA, SupportB&& supportB, const Eigen::Vector3d& d, GjkVertex& x) {
  x.a = supportA(d);
  x.b = supportB(Eigen::Vector3d(-d));
  x.w = x.a - x.b;
}

struct GjkResult {
  bool separated = false;  ///< certified apart; false: overlap (below) or no convergence
  bool overlap = false;    ///< the origin is (within tolerance) in A - B: touching or penetrating
  double distance = 0.0;
  double gap = 0.0;  ///< certified: distance - gap <= true distance <= distance
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero(), p2 = Eigen::Vector3d::Zero();  ///< witness points on A, B
  int iterations = 0;
  /// The last simplex: with 4 vertices and !separated, a tetrahedron that contains the origin
  /// (the shapes overlap: the start of EPA, epa_penetration.hpp).
  GjkVertex simplex[4];
  int simplex_size = 0;
};

/// supportA(d) / supportB(d): a point of A / B extreme along d (in W). `dir0`: a first guess of
/// the direction from B to A (any non-zero vector). tolerance: absolute, metres.
template <typename SupportA, typename SupportB>
GjkResult gjkDistance(SupportA&& supportA, SupportB&& supportB, const Eigen::Vector3d& dir0, double tolerance,
                      int max_iterations = 128) {
  using Vertex = GjkVertex;
  GjkResult out;
  Vertex* s = out.simplex;
  int& ns = out.simplex_size;
  // The support point towards the origin: A - B extreme along -dir_BA.
  auto addSupport = [&](const Eigen::Vector3d& dir_BA, Vertex& x) {
    minkowskiSupport(supportA, supportB, Eigen::Vector3d(-dir_BA), x);
  };
  addSupport(dir0.squaredNorm() > 0 ? dir0 : Eigen::Vector3d::UnitX(), s[0]);
  ns = 1;
  Eigen::Vector3d v = s[0].w;
  double mu[4] = {1, 0, 0, 0};
  // The answer at the current simplex: distance ||v||, witness points from the barycentric
  // coordinates of v applied to the support points of A and B.
  auto finish = [&](double distance, bool separated) {
    out.separated = separated;
    out.distance = distance;
    out.p1.setZero();
    out.p2.setZero();
    for (int i = 0; i < ns; ++i) {
      out.p1 += mu[i] * s[i].a;
      out.p2 += mu[i] * s[i].b;
    }
    return out;
  };
  for (int it = 0; it < max_iterations; ++it) {
    out.iterations = it + 1;
    const double vn = v.norm();
    if (vn <= tolerance) {  // touching or penetrating: not this routine's case (EPA's)
      out.overlap = true;
      return out;
    }
    Vertex x;
    addSupport(v, x);
    const double lower = v.dot(x.w) / vn;  // A - B lies in {y : v.y >= v.w}: distance >= lower
    out.gap = vn - lower;
    if (out.gap <= tolerance) return finish(vn, lower > 0.0);
    if (ns == 4) {  // the origin is inside the tetrahedron (no face was closer)
      out.overlap = true;
      return out;
    }
    s[ns++] = x;
    // Closest point of conv(s) to the origin: over every face, the affine minimum-norm point
    // whose barycentric coordinates are all positive; the smallest of them.
    double best = std::numeric_limits<double>::infinity();
    int best_mask = 0;
    double best_mu[4] = {0, 0, 0, 0};
    for (int mask = 1; mask < (1 << ns); ++mask) {
      int idx[4], k = 0;
      for (int i = 0; i < ns; ++i)
        if (mask & (1 << i)) idx[k++] = i;
      // y = w0 + sum_j l_j (w_j - w0): normal equations G l = -E^T w0.
      double lam[4] = {1, 0, 0, 0};
      if (k > 1) {
        // Fixed capacity (3 x 3): no heap allocation in the control loop.
        using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
        using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
        Small G(k - 1, k - 1);
        SmallVec r(k - 1);
        Eigen::Vector3d e[3];
        for (int j = 1; j < k; ++j) e[j - 1] = s[idx[j]].w - s[idx[0]].w;
        double scale = 0.0;
        for (int p = 0; p < k - 1; ++p) {
          for (int q = 0; q < k - 1; ++q) G(p, q) = e[p].dot(e[q]);
          r[p] = -e[p].dot(s[idx[0]].w);
          scale = std::max(scale, G(p, p));
        }
        // An affinely dependent face (a degenerate simplex) is skipped: its points are covered
        // by its smaller faces.
        if (!(std::abs(G.determinant()) > 1e-14 * std::pow(scale, k - 1))) continue;
        const SmallVec l = G.ldlt().solve(r);
        double sum = 0.0;
        bool positive = true;
        for (int j = 1; j < k; ++j) {
          lam[j] = l[j - 1];
          sum += lam[j];
          positive = positive && lam[j] > 0.0;
        }
        lam[0] = 1.0 - sum;
        if (!positive || lam[0] <= 0.0) continue;
      }
      Eigen::Vector3d y = Eigen::Vector3d::Zero();
      for (int j = 0; j < k; ++j) y += lam[j] * s[idx[j]].w;
      const double n2 = y.squaredNorm();
      if (n2 < best) {
        best = n2;
        best_mask = mask;
        for (int j = 0; j < 4; ++j) best_mu[j] = 0.0;
        for (int j = 0; j < k; ++j) best_mu[idx[j]] = lam[j];
      }
    }
    if (best_mask == 0) return out;  // every face degenerate: not certified (the caller falls back)
    // Keep the vertices of the closest face.
    int m = 0;
    Eigen::Vector3d vnew = Eigen::Vector3d::Zero();
    for (int i = 0; i < ns; ++i) {
      if (!(best_mask & (1 << i))) continue;
      s[m] = s[i];
      mu[m] = best_mu[i];
      vnew += mu[m] * s[m].w;
      ++m;
    }
    ns = m;
    if (vnew.squaredNorm() >= v.squaredNorm() * (1.0 - 1e-15)) {
      // No progress (rounding): certify the closest point as it is.
      v = vnew;
      const double vn2 = v.norm();
      if (vn2 <= tolerance) {
        out.overlap = true;
        return out;
      }
      Vertex y;
      addSupport(v, y);
      out.gap = vn2 - v.dot(y.w) / vn2;
      return finish(vn2, out.gap <= tolerance && v.dot(y.w) > 0.0);
    }
    v = vnew;
  }
  return out;
}

}  // namespace hqp::geometry::detail
