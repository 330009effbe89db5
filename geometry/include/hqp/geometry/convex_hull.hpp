#pragma once
// 3-D convex hull of a point set (incremental algorithm, randomised insertion order).

#include <Eigen/Core>
#include <array>
#include <vector>

namespace hqp::geometry {

struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;     ///< hull vertices only (a subset of the input)
  std::vector<std::array<int, 3>> triangles; ///< counter-clockwise seen from outside
};

/// Convex hull of `points`. Points closer than a relative tolerance (1e-9 of the bounding box
/// size) to a face are treated as inside; a point inserted before the points that later make it
/// coplanar may remain as a (harmless) vertex on a face. The input's winding and
/// orientation are irrelevant (mirrored meshes are fine): the hull is built from points only.
/// Throws std::invalid_argument if the points are fewer than 4 or all coplanar.
ConvexHull computeConvexHull(const std::vector<Eigen::Vector3d>& points);

/// A convex polytope with fewer vertices that CONTAINS `hull` (it is the intersection of
/// supporting half-spaces of the hull, so no point of the hull is lost), built greedily: start
/// from the 26 k-DOP directions, then repeatedly add the hull face plane that the farthest
/// outside vertex violates most, until no vertex lies more than `tolerance` (metres) outside any
/// hull face plane, or `max_planes` planes are used. `inflation` receives the exact one-sided
/// Hausdorff distance (the largest distance from a point of the result to the hull), which can
/// exceed `tolerance` a little at sharp hull edges. tolerance <= 0 returns the hull unchanged.
ConvexHull simplifyConvexHull(const ConvexHull& hull, double tolerance, int max_planes = 256,
                              double* inflation = nullptr);

/// Distance from a point to a closed triangulated convex surface (0 inside).
double distanceToHull(const ConvexHull& hull, const Eigen::Vector3d& p);

}  // namespace hqp::geometry
