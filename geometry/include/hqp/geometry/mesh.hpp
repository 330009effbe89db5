#pragma once
// Collision mesh loading (binary/ASCII STL, COLLADA .dae) through assimp.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace hqp::geometry {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;       ///< metres, in the mesh (geometry) frame
  std::vector<std::array<int, 3>> triangles;
};

/// Loads every triangle of a mesh file, with the file's node transforms applied and each vertex
/// multiplied component-wise by `scale` (a negative component mirrors). COLLADA scenes are
/// brought to Z-up according to their `up_axis` (Y_UP, the default, is rotated y -> z). Throws std::runtime_error
/// naming the file if it is missing or unreadable.
TriangleMesh loadMesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace hqp::geometry
