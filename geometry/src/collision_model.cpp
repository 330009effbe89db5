// URDF <collision> elements -> CollisionModel (robot bodies and self pairs).
#include "hqp/geometry/collision_model.hpp"

#include <filesystem>
#include <map>
#include <stdexcept>

#include "urdf_util.hpp"

namespace hqp::geometry {
namespace {

namespace fs = std::filesystem;

std::string resolveMesh(const std::string& uri, const fs::path& urdf_dir,
                        const std::vector<std::string>& package_dirs, const std::string& link) {
  std::vector<fs::path> candidates;
  const std::string pkg = "package://", file = "file://";
  if (uri.rfind(pkg, 0) == 0) {
    const std::string rest = uri.substr(pkg.size());
    const auto slash = rest.find('/');
    const std::string tail = slash == std::string::npos ? rest : rest.substr(slash + 1);
    for (const auto& dir : package_dirs) {
      candidates.push_back(fs::path(dir) / rest);
      candidates.push_back(fs::path(dir) / tail);
    }
  } else if (uri.rfind(file, 0) == 0) {
    candidates.push_back(uri.substr(file.size()));
  } else if (fs::path(uri).is_absolute()) {
    candidates.push_back(uri);
  } else {
    candidates.push_back(urdf_dir / uri);
  }
  for (const auto& c : candidates)
    if (fs::is_regular_file(c)) return c.string();
  std::string tried;
  for (const auto& c : candidates) tried += " '" + c.string() + "'";
  throw std::runtime_error("link '" + link + "': collision mesh '" + uri + "' not found (tried" +
                           (tried.empty() ? std::string(" nothing: no package_dirs") : tried) + ")");
}

struct Element {
  ShapeSpec shape;
  Eigen::Isometry3d X_LG;
  bool used = false;
};

ShapeSpec toShape(const urdf::Geometry& g, const fs::path& urdf_dir, const CollisionOptions& options,
                  const std::string& link) {
  ShapeSpec s;
  switch (g.type) {
    case urdf::Geometry::SPHERE:
      s.type = ShapeType::kSphere;
      s.radius = static_cast<const urdf::Sphere&>(g).radius;
      break;
    case urdf::Geometry::BOX: {
      const auto& d = static_cast<const urdf::Box&>(g).dim;
      s.type = ShapeType::kBox;
      s.box_size = Eigen::Vector3d(d.x, d.y, d.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      s.type = ShapeType::kCylinder;
      s.radius = c.radius;
      s.length = c.length;
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      s.type = ShapeType::kConvex;
      s.mesh_file = resolveMesh(m.filename, urdf_dir, options.package_dirs, link);
      s.scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
      break;
    }
    default:
      throw std::runtime_error("link '" + link + "': unsupported collision geometry type");
  }
  return s;
}

/// Panda pattern: a cylinder plus two spheres of its radius centred on its end caps -> capsule.
void mergeCapsules(std::vector<Element>& elements) {
  for (Element& cyl : elements) {
    if (cyl.used || cyl.shape.type != ShapeType::kCylinder) continue;
    const double r = cyl.shape.radius, tol = 1e-6 + 1e-3 * r;
    const Eigen::Vector3d ends[2] = {cyl.X_LG * Eigen::Vector3d(0, 0, 0.5 * cyl.shape.length),
                                     cyl.X_LG * Eigen::Vector3d(0, 0, -0.5 * cyl.shape.length)};
    Element* caps[2] = {nullptr, nullptr};
    for (int e = 0; e < 2; ++e)
      for (Element& s : elements)
        if (!s.used && &s != caps[0] && s.shape.type == ShapeType::kSphere &&
            std::abs(s.shape.radius - r) < tol && (s.X_LG.translation() - ends[e]).norm() < tol) {
          caps[e] = &s;
          break;
        }
    if (!caps[0] || !caps[1]) continue;
    caps[0]->used = caps[1]->used = true;
    cyl.shape.type = ShapeType::kCapsule;
  }
}

}  // namespace

int CollisionModel::bodyId(const std::string& name) const {
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  throw std::out_of_range("unknown collision body '" + name + "'");
}

std::vector<std::string> CollisionModel::collisionLinks() const {
  std::vector<std::string> links;
  for (const auto& b : bodies)
    if (!b.obstacle && (links.empty() || links.back() != b.link)) links.push_back(b.link);
  return links;
}

CollisionModel loadCollisionModel(const Model& model, const std::string& urdf_path,
                                  const CollisionOptions& options) {
  urdf::ModelInterfaceSharedPtr urdf = parseUrdfOrThrow(urdf_path);
  const fs::path urdf_dir = fs::path(urdf_path).parent_path();
  CollisionModel out;
  // Follow the model's frame order (depth-first), so bodies of one link are contiguous.
  std::map<std::pair<std::string, std::array<double, 3>>, std::shared_ptr<const fcl::CollisionGeometryd>> cache;
  for (const Frame& frame : model.frames) {
    if (frame.kind != FrameKind::kLink) continue;
    auto link = urdf->getLink(frame.name);
    if (!link) continue;
    std::vector<Element> elements;
    for (const auto& c : link->collision_array)
      if (c && c->geometry)
        elements.push_back({toShape(*c->geometry, urdf_dir, options, link->name), toIsometry(c->origin)});
    if (options.merge_capsules) mergeCapsules(elements);
    int count = 0;
    for (const Element& e : elements) count += e.used ? 0 : 1;
    int k = 0;
    for (const Element& e : elements) {
      if (e.used) continue;
      CollisionBody body;
      body.name = count == 1 ? link->name : link->name + "_" + std::to_string(k);
      ++k;
      body.link = link->name;
      body.frame = model.frameId(link->name);
      body.joint = frame.joint;
      body.X_JG = frame.X_JF * e.X_LG;
      const auto key = std::make_pair(e.shape.mesh_file, std::array<double, 3>{e.shape.scale.x(),
                                                                             e.shape.scale.y(), e.shape.scale.z()});
      auto hit = e.shape.type == ShapeType::kConvex ? cache.find(key) : cache.end();
      if (hit != cache.end()) {
        const CollisionBody& twin = *std::find_if(out.bodies.begin(), out.bodies.end(),
                                                  [&](const CollisionBody& b) { return b.geometry == hit->second; });
        body.shape = twin.shape;
        body.geometry = twin.geometry;
        body.hull_graph = twin.hull_graph;
        body.hull_vertices = twin.hull_vertices;
        body.exact_hull_vertices = twin.exact_hull_vertices;
        body.hull_inflation = twin.hull_inflation;
        body.p_GS = twin.p_GS;
        body.bounding_radius = twin.bounding_radius;
        body.X_GB = twin.X_GB;
        body.box_half = twin.box_half;
      } else {
        try {
          makeGeometry(e.shape, body, options.hull_tolerance);
        } catch (const std::exception& ex) {
          throw std::runtime_error("link '" + link->name + "': " + ex.what());
        }
        if (e.shape.type == ShapeType::kConvex) cache.emplace(key, body.geometry);
      }
      out.bodies.push_back(std::move(body));
    }
  }
  const int n = static_cast<int>(out.bodies.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (out.bodies[a].link != out.bodies[b].link) out.pairs.push_back({a, b});
  return out;
}

int addObstacle(CollisionModel& collision, const std::string& name, const ShapeSpec& shape,
                const Eigen::Isometry3d& X_WO) {
  for (const auto& b : collision.bodies)
    if (b.name == name) throw std::runtime_error("obstacle '" + name + "': name already used");
  CollisionBody body;
  body.name = name;
  body.obstacle = true;
  body.X_JG = X_WO;
  makeGeometry(shape, body);
  const int id = static_cast<int>(collision.bodies.size());
  collision.bodies.push_back(std::move(body));
  for (int i = 0; i < id; ++i)
    if (!collision.bodies[i].obstacle) collision.pairs.push_back({i, id});
  return id;
}

}  // namespace hqp::geometry
