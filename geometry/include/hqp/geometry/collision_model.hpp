#pragma once
// Collision geometry of a robot (from the URDF <collision> elements) and of world obstacles, as
// FCL convex shapes, and the list of pairs to check.
//
// Meshes become convex hulls (fcl::Convex), never BVH models: FCL's mesh BVH returns no
// penetration depth (distance 0 in contact), while GJK/EPA on convex shapes gives the signed
// distance that the velocity damper needs through contact. The hulls are simplified to a
// containing polytope (CollisionOptions::hull_tolerance, default 2 mm; the measured inflation is
// in CollisionBody::hull_inflation).
// See geometry/README.md for the measured speed and accuracy.

#include <fcl/geometry/collision_geometry.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "hqp/geometry/model.hpp"

namespace hqp::geometry {

enum class ShapeType { kBox, kSphere, kCylinder, kCapsule, kConvex };

/// A primitive or mesh description (URDF <geometry>, or an obstacle).
struct ShapeSpec {
  ShapeType type = ShapeType::kSphere;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< full side lengths, metres (kBox)
  double radius = 0.0;                                 ///< kSphere, kCylinder, kCapsule
  double length = 0.0;                                 ///< along z, kCylinder, kCapsule
  std::string mesh_file;                               ///< resolved path (kConvex)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();     ///< mesh scale, may be negative (mirror)
};

/// Vertices and vertex adjacency of a convex hull, for hill-climbing support queries in GJK.
struct HullGraph {
  std::vector<Eigen::Vector3d> vertices;  ///< in G
  std::vector<int> offsets;               ///< neighbours of v: neighbors[offsets[v] .. offsets[v + 1])
  std::vector<int> neighbors;
};

/// One collision geometry G rigidly attached to a joint's body (or to the world).
struct CollisionBody {
  std::string name;          ///< "<link>" or "<link>_<k>" (k-th geometry of the link); obstacle name
  std::string link;          ///< URDF link name; empty for obstacles
  int frame = -1;            ///< the link's frame index; -1 for obstacles
  int joint = -1;            ///< supporting joint; -1 for the world (obstacles, fixed base links)
  Eigen::Isometry3d X_JG = Eigen::Isometry3d::Identity();  ///< G in the joint frame (W if joint -1)
  ShapeSpec shape;
  std::shared_ptr<const fcl::CollisionGeometryd> geometry;
  std::shared_ptr<const HullGraph> hull_graph;  ///< kConvex: the vertices of `geometry` and their edges
  int hull_vertices = 0;        ///< vertices of the convex shape given to FCL (kConvex)
  int exact_hull_vertices = 0;  ///< vertices of the mesh's exact convex hull (kConvex)
  double hull_inflation = 0.0;  ///< how far (metres) the simplified hull reaches beyond the exact one
  Eigen::Vector3d p_GS = Eigen::Vector3d::Zero();  ///< bounding sphere centre in G (broad phase)
  double bounding_radius = 0.0;                    ///< bounding sphere radius, metres
  Eigen::Isometry3d X_GB = Eigen::Isometry3d::Identity();  ///< oriented bounding box B in G
  Eigen::Vector3d box_half = Eigen::Vector3d::Zero();      ///< its half sides, metres
  bool obstacle = false;
};

/// A pair to check: indices into CollisionModel::bodies.
struct CollisionPair {
  int first = -1, second = -1;
};

struct CollisionModel {
  std::vector<CollisionBody> bodies;
  std::vector<CollisionPair> pairs;

  /// Index of a body by name; throws std::out_of_range naming it when unknown.
  int bodyId(const std::string& name) const;
  /// Distinct link names carrying geometry, in body order.
  std::vector<std::string> collisionLinks() const;
};

/// Default CollisionOptions::hull_tolerance: 2 mm.
inline constexpr double kDefaultHullTolerance = 0.002;

struct CollisionOptions {
  /// Directories searched for `package://NAME/rest`: DIR/NAME/rest is tried, then DIR/rest.
  std::vector<std::string> package_dirs;
  /// Replace a cylinder (radius r, length L) with two spheres of radius r at its end-cap centres
  /// by one capsule, the pattern of panda_collision.urdf.
  bool merge_capsules = true;
  /// Mesh hulls are simplified to a containing polytope with at most about this much
  /// inflation (metres; see simplifyConvexHull and geometry/README.md). 0: exact hulls.
  double hull_tolerance = kDefaultHullTolerance;
};

/// Builds the robot's collision bodies from the URDF's <collision> elements (visuals ignored)
/// and all self pairs between bodies of different links (filter them with removeDisabledPairs).
/// Relative mesh paths are relative to the URDF's folder. Throws std::runtime_error naming the
/// file and link for a missing mesh, or an unsupported geometry.
CollisionModel loadCollisionModel(const Model& model, const std::string& urdf_path,
                                  const CollisionOptions& options = {});

/// Builds the FCL geometry (and bounding sphere and box) of a shape into body. A mesh becomes
/// its convex hull, simplified with `hull_tolerance` (see CollisionOptions).
void makeGeometry(const ShapeSpec& shape, CollisionBody& body, double hull_tolerance = kDefaultHullTolerance);

/// Adds an obstacle fixed in the world at X_WO and pairs it with every robot body (mesh hulls
/// simplified with kDefaultHullTolerance).
/// Returns its body index. Create CollisionData after adding obstacles.
int addObstacle(CollisionModel& collision, const std::string& name, const ShapeSpec& shape,
                const Eigen::Isometry3d& X_WO);

/// Reads obstacles from a JSON file:
/// {"obstacles": [{"name": "table", "type": "box", "size": [x, y, z], "xyz": [..], "rpy": [..]},
///                {"name": "ball", "type": "sphere", "radius": r, "xyz": [..]},
///                {"type": "cylinder" | "capsule", "radius": r, "length": l, ...},
///                {"type": "mesh", "file": "relative/to/json.stl", "scale": [..], ...}]}
/// Throws std::runtime_error naming the file on error. Returns the number added.
int loadObstacles(CollisionModel& collision, const std::string& json_path);

}  // namespace hqp::geometry
