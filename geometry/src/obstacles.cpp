// World obstacles from a JSON file (format in collision_model.hpp).
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "hqp/geometry/collision_model.hpp"

namespace hqp::geometry {
namespace {

Eigen::Vector3d vec3(const nlohmann::json& j, const char* key, const Eigen::Vector3d& fallback) {
  if (!j.contains(key)) return fallback;
  const auto& a = j.at(key);
  if (!a.is_array() || a.size() != 3) throw std::runtime_error(std::string("'") + key + "' must be 3 numbers");
  return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
}

}  // namespace

int loadObstacles(CollisionModel& collision, const std::string& json_path) {
  std::ifstream in(json_path);
  if (!in) throw std::runtime_error("cannot open obstacle file '" + json_path + "'");
  int added = 0;
  try {
    const nlohmann::json doc = nlohmann::json::parse(in);
    for (const auto& o : doc.at("obstacles")) {
      const std::string name = o.value("name", "obstacle_" + std::to_string(added));
      try {
        const std::string type = o.at("type").get<std::string>();
        ShapeSpec s;
        if (type == "box") {
          s.type = ShapeType::kBox;
          s.box_size = vec3(o, "size", Eigen::Vector3d::Zero());
        } else if (type == "sphere") {
          s.type = ShapeType::kSphere;
          s.radius = o.at("radius").get<double>();
        } else if (type == "cylinder" || type == "capsule") {
          s.type = type == "cylinder" ? ShapeType::kCylinder : ShapeType::kCapsule;
          s.radius = o.at("radius").get<double>();
          s.length = o.at("length").get<double>();
        } else if (type == "mesh") {
          s.type = ShapeType::kConvex;
          const std::filesystem::path file = o.at("file").get<std::string>();
          s.mesh_file = file.is_absolute() ? file.string()
                                           : (std::filesystem::path(json_path).parent_path() / file).string();
          s.scale = vec3(o, "scale", Eigen::Vector3d::Ones());
        } else {
          throw std::runtime_error("unknown type '" + type + "'");
        }
        const Eigen::Vector3d xyz = vec3(o, "xyz", Eigen::Vector3d::Zero());
        const Eigen::Vector3d rpy = vec3(o, "rpy", Eigen::Vector3d::Zero());
        Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
        X_WO.translation() = xyz;
        X_WO.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX())).toRotationMatrix();
        addObstacle(collision, name, s, X_WO);
      } catch (const std::exception& e) {
        // Which obstacle: "box with a non-positive side" alone did not say.
        throw std::runtime_error("obstacle " + std::to_string(added) + " ('" + name + "'): " + e.what());
      }
      ++added;
    }
  } catch (const std::exception& e) {
    throw std::runtime_error("obstacle file '" + json_path + "': " + e.what());
  }
  return added;
}

}  // namespace hqp::geometry
