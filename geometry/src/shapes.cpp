// ShapeSpec -> FCL geometry and bounding sphere.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/convex_hull.hpp"
#include "hqp/geometry/mesh.hpp"

namespace hqp::geometry {

namespace {

/// Smallest box, of the G-aligned one and the one along the principal axes of the vertices.
void fitBox(const std::vector<Eigen::Vector3d>& v, CollisionBody& body) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& x : v) mean += x;
  mean /= static_cast<double>(v.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& x : v) cov += (x - mean) * (x - mean).transpose();
  Eigen::Matrix3d pca = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors();
  if (pca.determinant() < 0) pca.col(2) = -pca.col(2);
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Matrix3d& R : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), pca}) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& x : v) {
      const Eigen::Vector3d y = R.transpose() * x;
      lo = lo.cwiseMin(y), hi = hi.cwiseMax(y);
    }
    const Eigen::Vector3d half = 0.5 * (hi - lo);
    if (half.prod() < best) {
      best = half.prod();
      body.X_GB.linear() = R;
      body.X_GB.translation() = R * (0.5 * (lo + hi));
      body.box_half = half;
    }
  }
}

}  // namespace

void makeGeometry(const ShapeSpec& s, CollisionBody& body, double hull_tolerance) {
  body.shape = s;
  body.p_GS.setZero();
  body.X_GB.setIdentity();
  body.hull_vertices = body.exact_hull_vertices = 0;
  body.hull_inflation = 0.0;
  body.hull_graph.reset();
  std::shared_ptr<fcl::CollisionGeometryd> g;
  switch (s.type) {
    case ShapeType::kBox:
      if ((s.box_size.array() <= 0.0).any()) throw std::runtime_error("box with a non-positive side");
      g = std::make_shared<fcl::Boxd>(s.box_size);
      body.bounding_radius = 0.5 * s.box_size.norm();
      body.box_half = 0.5 * s.box_size;
      break;
    case ShapeType::kSphere:
      if (s.radius <= 0.0) throw std::runtime_error("sphere with a non-positive radius");
      g = std::make_shared<fcl::Sphered>(s.radius);
      body.bounding_radius = s.radius;
      body.box_half.setConstant(s.radius);
      break;
    case ShapeType::kCylinder:
      if (s.radius <= 0.0 || s.length <= 0.0) throw std::runtime_error("degenerate cylinder");
      g = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
      body.bounding_radius = std::hypot(s.radius, 0.5 * s.length);
      body.box_half = Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length);
      break;
    case ShapeType::kCapsule:
      if (s.radius <= 0.0 || s.length < 0.0) throw std::runtime_error("degenerate capsule");
      g = std::make_shared<fcl::Capsuled>(s.radius, s.length);
      body.bounding_radius = s.radius + 0.5 * s.length;
      body.box_half = Eigen::Vector3d(s.radius, s.radius, s.radius + 0.5 * s.length);
      break;
    case ShapeType::kConvex: {
      const TriangleMesh mesh = loadMesh(s.mesh_file, s.scale);
      ConvexHull hull;
      try {
        const ConvexHull exact = computeConvexHull(mesh.vertices);
        body.exact_hull_vertices = static_cast<int>(exact.vertices.size());
        hull = simplifyConvexHull(exact, hull_tolerance, 256, &body.hull_inflation);
        if (hull.vertices.size() >= exact.vertices.size()) {  // no gain: keep the exact hull
          hull = exact;
          body.hull_inflation = 0.0;
        }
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
      fitBox(hull.vertices, body);
      auto graph = std::make_shared<HullGraph>();
      graph->vertices = hull.vertices;
      std::vector<std::vector<int>> adj(hull.vertices.size());
      for (const auto& t : hull.triangles)
        for (int k = 0; k < 3; ++k) adj[t[k]].push_back(t[(k + 1) % 3]), adj[t[(k + 1) % 3]].push_back(t[k]);
      graph->offsets.push_back(0);
      for (auto& a : adj) {
        std::sort(a.begin(), a.end());
        a.erase(std::unique(a.begin(), a.end()), a.end());
        graph->neighbors.insert(graph->neighbors.end(), a.begin(), a.end());
        graph->offsets.push_back(static_cast<int>(graph->neighbors.size()));
      }
      body.hull_graph = graph;
      break;
    }
  }
  g->computeLocalAABB();
  body.geometry = g;
}

}  // namespace hqp::geometry
