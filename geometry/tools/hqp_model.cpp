// hqp-model: inspect what the controller sees of a robot (summary, placements, Jacobians, CoM,
// pair distances with their Jacobians). Exits 1 with a message on error, 2 on bad usage.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/distance.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "hqp/geometry/srdf.hpp"

using namespace hqp::geometry;
using nlohmann::json;

namespace {

const char* kUsage =
    "usage: hqp-model --urdf FILE [--srdf FILE] [--free-flyer] [--q VALUES|STATE]\n"
    "                 [--frames A,B,..] [--pairs all|LINK1:LINK2,..] [--margin M] [--obstacles FILE]\n"
    "                 [--package-dir DIR] [--hull-tolerance MM] [--json]\n"
    "  Without --q: prints the model summary (joints, limits, frames, collision bodies, pairs).\n"
    "  --q: comma-separated nq values (free-flyer first: x y z qx qy qz qw), or the name of an\n"
    "       SRDF group_state (e.g. half_sitting), or 'neutral'. Then prints, for that configuration,\n"
    "       the placements and 6 x nv world-aligned Jacobians of --frames, the CoM and its Jacobian,\n"
    "       and the distances (with witness points, normal and 1 x nv Jacobian) of the enabled pairs\n"
    "       within --margin (default 0.05 m; --pairs all: every enabled pair, or the named ones).\n"
    "  --hull-tolerance: mesh hull simplification, mm (default 2; 0: exact convex hulls).\n"
    "  --json: JSON output (otherwise text).\n";

/// A finite number spanning the whole text, else exit 2 naming the flag (std::stod alone
/// aborted the tool on "--margin x" and read "0.1x" as 0.1).
double numberOrExit(const std::string& flag, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    std::cerr << "hqp-model: " << flag << ": expected a number, got '" << text << "'\n";
    std::exit(2);
  }
  return v;
}

/// numberOrExit, and >= 0 (a distance: a negative one listed no pair and said nothing).
double nonNegativeOrExit(const std::string& flag, const std::string& text) {
  const double v = numberOrExit(flag, text);
  if (v < 0) {
    std::cerr << "hqp-model: " << flag << ": must be >= 0, got " << text << "\n";
    std::exit(2);
  }
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

json matrixJson(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (int r = 0; r < M.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < M.cols(); ++c) row.push_back(M(r, c));
    rows.push_back(row);
  }
  return rows;
}
json vec(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

const char* typeName(JointType t) {
  return t == JointType::kFreeFlyer ? "free_flyer" : t == JointType::kRevolute ? "revolute" : "prismatic";
}
const char* shapeName(ShapeType t) {
  switch (t) {
    case ShapeType::kBox: return "box";
    case ShapeType::kSphere: return "sphere";
    case ShapeType::kCylinder: return "cylinder";
    case ShapeType::kCapsule: return "capsule";
    default: return "convex";
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string urdf, srdf_path, q_arg, frames_arg, pairs_arg, obstacles;
  CollisionOptions copt;
  bool free_flyer = false, as_json = false;
  double margin = 0.05;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "hqp-model: " << a << " needs a value\n" << kUsage;
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") { std::cout << kUsage; return 0; }
    else if (a == "--urdf") urdf = value();
    else if (a == "--srdf") srdf_path = value();
    else if (a == "--free-flyer") free_flyer = true;
    else if (a == "--q") q_arg = value();
    else if (a == "--frames") frames_arg = value();
    else if (a == "--pairs") pairs_arg = value();
    else if (a == "--margin") margin = nonNegativeOrExit(a, value());
    else if (a == "--obstacles") obstacles = value();
    else if (a == "--package-dir") copt.package_dirs.push_back(value());
    else if (a == "--hull-tolerance") copt.hull_tolerance = 1e-3 * nonNegativeOrExit(a, value());
    else if (a == "--json") as_json = true;
    else { std::cerr << "hqp-model: unknown option '" << a << "'\n" << kUsage; return 2; }
  }
  if (urdf.empty()) { std::cerr << "hqp-model: --urdf is required\n" << kUsage; return 2; }
  try {
    const Model m = loadModel(urdf, {free_flyer});
    CollisionModel c = loadCollisionModel(m, urdf, copt);
    Srdf srdf;
    int total_pairs = static_cast<int>(c.pairs.size());
    if (!srdf_path.empty()) {
      srdf = loadSrdf(srdf_path);
      removeDisabledPairs(m, c, srdf);
    }
    if (!obstacles.empty()) loadObstacles(c, obstacles);
    json out;
    out["robot"] = m.name;
    out["nq"] = m.nq;
    out["nv"] = m.nv;
    out["mass"] = m.total_mass;
    if (q_arg.empty()) {  // summary
      for (const Joint& j : m.joints)
        out["joints"].push_back({{"name", j.name}, {"type", typeName(j.type)}, {"idx_q", j.idx_q}, {"idx_v", j.idx_v},
                                 {"q_min", j.q_min}, {"q_max", j.q_max}, {"v_max", j.v_max},
                                 {"parent", j.parent < 0 ? std::string("world") : m.joints[j.parent].name}});
      for (const Frame& f : m.frames)
        out["frames"].push_back({{"name", f.name}, {"kind", f.kind == FrameKind::kLink ? "link" : "fixed_joint"},
                                 {"joint", f.joint < 0 ? std::string("world") : m.joints[f.joint].name}});
      for (const CollisionBody& b : c.bodies)
        out["collision_bodies"].push_back({{"name", b.name}, {"link", b.link}, {"shape", shapeName(b.shape.type)},
                                           {"hull_vertices", b.hull_vertices}, {"exact_hull_vertices", b.exact_hull_vertices},
                                           {"hull_inflation", b.hull_inflation}, {"mesh", b.shape.mesh_file}});
      out["pairs_total"] = total_pairs;
      out["pairs_enabled"] = c.pairs.size();
      for (const CollisionPair& p : c.pairs)
        out["enabled_pairs"].push_back({c.bodies[p.first].name, c.bodies[p.second].name});
      if (as_json) { std::cout << out.dump(1) << "\n"; return 0; }
      std::printf("robot %s: nq %d, nv %d, mass %.3f kg\njoints (%zu):\n", m.name.c_str(), m.nq, m.nv, m.total_mass,
                  m.joints.size());
      for (const Joint& j : m.joints)
        std::printf("  %-32s %-10s q[%d] v[%d]  [%g, %g]  |v| <= %g\n", j.name.c_str(), typeName(j.type), j.idx_q,
                    j.idx_v, j.q_min, j.q_max, j.v_max);
      std::printf("frames: %zu\ncollision bodies (%zu):\n", m.frames.size(), c.bodies.size());
      for (const CollisionBody& b : c.bodies) {
        char hull[96] = "";
        if (b.hull_vertices)
          std::snprintf(hull, sizeof hull, "%d hull vertices (exact hull %d, inflated <= %.2f mm)", b.hull_vertices,
                        b.exact_hull_vertices, b.hull_inflation * 1e3);
        std::printf("  %-36s %-8s %s\n", b.name.c_str(), shapeName(b.shape.type), hull);
      }
      std::printf("pairs: %zu enabled of %d\n", c.pairs.size(), total_pairs);
      return 0;
    }
    // Configuration.
    Eigen::VectorXd q;
    if (q_arg == "neutral") q = m.neutralConfiguration();
    // Values when it has a comma or starts like a number ("nan,0,..." is values, and
    // refused as such); otherwise the name of a group_state.
    else if (q_arg.find(',') != std::string::npos || q_arg.find_first_of("0123456789") == 0 || q_arg[0] == '-' ||
             q_arg[0] == '.') {
      const auto items = split(q_arg, ',');
      if (static_cast<int>(items.size()) != m.nq)
        throw std::runtime_error("--q has " + std::to_string(items.size()) + " values, the model needs nq = " +
                                 std::to_string(m.nq));
      q.resize(m.nq);
      for (int i = 0; i < m.nq; ++i) q[i] = numberOrExit("--q value " + std::to_string(i), items[i]);
    } else {
      if (srdf_path.empty()) throw std::runtime_error("--q '" + q_arg + "' names a group_state: give --srdf");
      q = groupStateConfiguration(m, srdf, q_arg);
    }
    Data d(m);
    forwardKinematics(m, d, q);
    centerOfMassJacobian(m, d);
    out["q"] = vec(q);
    Matrix6X J(6, m.nv);
    for (const auto& name : split(frames_arg, ',')) {
      const int f = m.frameId(name);
      frameJacobian(m, d, f, ReferenceFrame::kWorldAligned, J);
      const Eigen::Quaterniond quat(d.X_WF[f].linear());
      out["frames"][name] = {{"p_WF", vec(d.X_WF[f].translation())},
                             {"quat_WF_xyzw", {quat.x(), quat.y(), quat.z(), quat.w()}},
                             {"R_WF", matrixJson(d.X_WF[f].linear())},
                             {"J_WF_world_aligned", matrixJson(J)}};
    }
    out["com"] = {{"p_WCom", vec(d.p_WCom)}, {"J_WCom", matrixJson(d.J_WCom)}};
    CollisionData cd(m, c);
    std::vector<PairDistance> results;
    if (pairs_arg.empty()) {
      const int n = computeDistances(m, d, c, cd, {margin});
      results.assign(cd.distances.begin(), cd.distances.begin() + n);
    } else {
      updateGeometryPlacements(d, c, cd);
      std::vector<std::pair<std::string, std::string>> wanted;
      for (const auto& p : split(pairs_arg, ',')) {
        if (p == "all") continue;
        const auto ab = split(p, ':');
        if (ab.size() != 2) throw std::runtime_error("--pairs entry '" + p + "' is not LINK1:LINK2");
        wanted.emplace_back(ab[0], ab[1]);
      }
      for (const auto& [a, b] : wanted) {  // names must exist
        c.bodyId(a);
        c.bodyId(b);
      }
      for (size_t k = 0; k < c.pairs.size(); ++k) {
        const std::string &a = c.bodies[c.pairs[k].first].name, &b = c.bodies[c.pairs[k].second].name;
        bool keep = wanted.empty();
        for (const auto& w : wanted) keep |= (w.first == a && w.second == b) || (w.first == b && w.second == a);
        if (!keep) continue;
        PairDistance r;
        r.J_d = Eigen::RowVectorXd::Zero(m.nv);
        computePairDistance(m, d, c, cd, static_cast<int>(k), r);
        results.push_back(r);
      }
    }
    out["margin"] = margin;
    out["pairs"] = json::array();
    for (const PairDistance& r : results)
      out["pairs"].push_back({{"body1", c.bodies[c.pairs[r.pair].first].name},
                              {"body2", c.bodies[c.pairs[r.pair].second].name}, {"distance", r.distance},
                              {"p_W1", vec(r.p_W1)}, {"p_W2", vec(r.p_W2)}, {"n_W", vec(r.n_W)},
                              {"J_d", vec(r.J_d.transpose())}});
    if (as_json) { std::cout << out.dump(1) << "\n"; return 0; }
    std::printf("CoM p_WCom = [%.6f %.6f %.6f] m\n", d.p_WCom.x(), d.p_WCom.y(), d.p_WCom.z());
    for (const auto& name : split(frames_arg, ',')) {
      const auto& p = d.X_WF[m.frameId(name)].translation();
      std::printf("frame %-28s p_WF = [%.6f %.6f %.6f] m\n", name.c_str(), p.x(), p.y(), p.z());
    }
    std::printf("%zu pair(s):\n", results.size());
    for (const PairDistance& r : results)
      std::printf("  %-32s %-32s d = %+.6f m\n", c.bodies[c.pairs[r.pair].first].name.c_str(),
                  c.bodies[c.pairs[r.pair].second].name.c_str(), r.distance);
    std::printf("(use --json for Jacobians)\n");
  } catch (const std::exception& e) {
    std::cerr << "hqp-model: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
