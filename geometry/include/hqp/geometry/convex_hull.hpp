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

}  // namespace hqp::geometry
