// ShapeSpec -> FCL geometry and bounding sphere.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <cmath>
#include <stdexcept>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/convex_hull.hpp"
#include "hqp/geometry/mesh.hpp"

namespace hqp::geometry {

void makeGeometry(const ShapeSpec& s, CollisionBody& body) {
  body.shape = s;
  body.p_GS.setZero();
  std::shared_ptr<fcl::CollisionGeometryd> g;
  switch (s.type) {
    case ShapeType::kBox:
      if ((s.box_size.array() <= 0.0).any()) throw std::runtime_error("box with a non-positive side");
      g = std::make_shared<fcl::Boxd>(s.box_size);
      body.bounding_radius = 0.5 * s.box_size.norm();
      break;
    case ShapeType::kSphere:
      if (s.radius <= 0.0) throw std::runtime_error("sphere with a non-positive radius");
      g = std::make_shared<fcl::Sphered>(s.radius);
      body.bounding_radius = s.radius;
      break;
    case ShapeType::kCylinder:
      if (s.radius <= 0.0 || s.length <= 0.0) throw std::runtime_error("degenerate cylinder");
      g = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
      body.bounding_radius = std::hypot(s.radius, 0.5 * s.length);
      break;
    case ShapeType::kCapsule:
      if (s.radius <= 0.0 || s.length < 0.0) throw std::runtime_error("degenerate capsule");
      g = std::make_shared<fcl::Capsuled>(s.radius, s.length);
      body.bounding_radius = s.radius + 0.5 * s.length;
      break;
    case ShapeType::kConvex: {
      const TriangleMesh mesh = loadMesh(s.mesh_file, s.scale);
      ConvexHull hull;
      try {
        hull = computeConvexHull(mesh.vertices);
      } catch (const std::exception& e) {
        throw std::runtime_error("mesh '" + s.mesh_file + "': " + e.what());
      }
      auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(hull.vertices);
      auto faces = std::make_shared<std::vector<int>>();
      faces->reserve(4 * hull.triangles.size());
      for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
      g = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
      Eigen::Vector3d lo = hull.vertices[0], hi = hull.vertices[0];
      for (const auto& v : hull.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      body.p_GS = 0.5 * (lo + hi);
      body.bounding_radius = 0.0;
      for (const auto& v : hull.vertices) body.bounding_radius = std::max(body.bounding_radius, (v - body.p_GS).norm());
      body.hull_vertices = static_cast<int>(hull.vertices.size());
      break;
    }
  }
  g->computeLocalAABB();
  body.geometry = g;
}

}  // namespace hqp::geometry
