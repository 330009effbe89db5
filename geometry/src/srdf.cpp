// SRDF: disable_collisions and group_state, read with tinyxml2.
#include "hqp/geometry/srdf.hpp"

#include <tinyxml2.h>

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

namespace hqp::geometry {

Srdf loadSrdf(const std::string& srdf_path) {
  tinyxml2::XMLDocument doc;
  const auto err = doc.LoadFile(srdf_path.c_str());
  if (err == tinyxml2::XML_ERROR_FILE_NOT_FOUND || err == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED)
    throw std::runtime_error("cannot open SRDF file '" + srdf_path + "'");
  if (err != tinyxml2::XML_SUCCESS)
    throw std::runtime_error("malformed SRDF file '" + srdf_path + "': " + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw std::runtime_error("malformed SRDF file '" + srdf_path + "': no <robot> element");
  Srdf srdf;
  srdf.file = srdf_path;
  for (auto* e = robot->FirstChildElement("disable_collisions"); e; e = e->NextSiblingElement("disable_collisions")) {
    const char* l1 = e->Attribute("link1");
    const char* l2 = e->Attribute("link2");
    if (!l1 || !l2)
      throw std::runtime_error("SRDF file '" + srdf_path + "': disable_collisions without link1/link2 (line " +
                               std::to_string(e->GetLineNum()) + ")");
    srdf.disabled_pairs.emplace_back(l1, l2);
  }
  for (auto* e = robot->FirstChildElement("group_state"); e; e = e->NextSiblingElement("group_state")) {
    GroupState gs;
    gs.name = e->Attribute("name") ? e->Attribute("name") : "";
    gs.group = e->Attribute("group") ? e->Attribute("group") : "";
    for (auto* j = e->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      const char* name = j->Attribute("name");
      const char* value = j->Attribute("value");
      if (!name || !value)
        throw std::runtime_error("SRDF file '" + srdf_path + "': group_state '" + gs.name +
                                 "' has a joint without name/value");
      // Every token a number (">>" stopped at "1.5abc" with 1.5, and read "abc" as no value).
      std::istringstream in(value);
      std::vector<double> values;
      for (std::string token; in >> token;) {
        char* end = nullptr;
        const double x = std::strtod(token.c_str(), &end);
        if (end != token.c_str() + token.size() || !std::isfinite(x))
          throw std::runtime_error("SRDF file '" + srdf_path + "': group_state '" + gs.name + "' joint '" + name +
                                   "': value '" + value + "' is not a list of numbers (line " +
                                   std::to_string(j->GetLineNum()) + ")");
        values.push_back(x);
      }
      gs.joints.emplace_back(name, std::move(values));
    }
    srdf.group_states.push_back(std::move(gs));
  }
  return srdf;
}

int removeDisabledPairs(const Model& model, CollisionModel& collision, const Srdf& srdf) {
  auto isLink = [&](const std::string& name) {
    const auto it = model.frame_index.find(name);
    return it != model.frame_index.end() && model.frames[static_cast<size_t>(it->second)].kind == FrameKind::kLink;
  };
  std::set<std::string> unknown;
  std::string first;
  for (const auto& [a, b] : srdf.disabled_pairs)
    for (const std::string* l : {&a, &b})
      if (!isLink(*l) && unknown.insert(*l).second && unknown.size() == 1) first = *l;
  if (!unknown.empty())
    throw std::runtime_error("SRDF file '" + srdf.file + "': disable_collisions names link '" + first + "'" +
                             (unknown.size() > 1 ? " (and " + std::to_string(unknown.size() - 1) + " other links)"
                                                 : std::string()) +
                             " that robot '" + model.name + "' (" + model.urdf_path +
                             ") does not have: an SRDF of another robot?");
  std::set<std::pair<std::string, std::string>> disabled;
  for (const auto& [a, b] : srdf.disabled_pairs) {
    disabled.emplace(a, b);
    disabled.emplace(b, a);
  }
  const size_t before = collision.pairs.size();
  std::vector<CollisionPair> kept;
  for (const CollisionPair& p : collision.pairs) {
    const CollisionBody& a = collision.bodies[p.first];
    const CollisionBody& b = collision.bodies[p.second];
    const bool self = !a.obstacle && !b.obstacle;
    if (self && disabled.count({a.link, b.link})) continue;
    kept.push_back(p);
  }
  collision.pairs = std::move(kept);
  return static_cast<int>(before - collision.pairs.size());
}

Eigen::VectorXd groupStateConfiguration(const Model& model, const Srdf& srdf, const std::string& name) {
  for (const GroupState& gs : srdf.group_states) {
    if (gs.name != name) continue;
    Eigen::VectorXd q = model.neutralConfiguration();
    for (const auto& [joint_name, values] : gs.joints) {
      const bool is_root = joint_name == "root_joint" || (model.free_flyer && joint_name == model.joints[0].name);
      if (is_root && !model.free_flyer) continue;
      const Joint& j = model.joints[model.jointId(joint_name)];
      if (static_cast<int>(values.size()) != j.nq)
        throw std::runtime_error("group_state '" + name + "': joint '" + joint_name + "' needs " +
                                 std::to_string(j.nq) + " values");
      for (int i = 0; i < j.nq; ++i) q[j.idx_q + i] = values[i];
      if (j.type == JointType::kFreeFlyer) q.segment<4>(j.idx_q + 3).normalize();
    }
    return q;
  }
  throw std::out_of_range("unknown group_state '" + name + "'");
}

}  // namespace hqp::geometry
