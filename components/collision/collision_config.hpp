// collision's settings: a JSON file (components/config/collision_*.json), then CLI flags.
// Relative paths in the file are relative to the file's folder. docs/components.md lists the keys.
#pragma once

#include <string>

#include "hqp/geometry/distance.hpp"

namespace hqp::components {

// Default d_inc = d_i + v x lag = 0.05 + 7 m/s x 20 ms: v the fastest a TALOS fingertip closed
// on the table (~7 mm per 1 kHz state, unreachable target, joints at their velocity bounds), lag
// 20 states, the oldest block the solver acts on before it holds (a block lag beyond 20 states
// is a hold; docs/deployment.md "Known limitations"). A pair farther than d_inc at a block's
// state cannot be within d_i before a block of a state 20 states later.
inline constexpr double kDefaultInclusionDistance = 0.19;

struct CollisionConfig {
  std::string urdf;
  std::string srdf;        // disabled pairs; "" = check every pair of different links
  std::string obstacles;   // JSON file of world obstacles (geometry's loadObstacles); "" = none
  bool free_flyer = false;
  std::string block_id = "self_collision";
  int level = -1;          // priority index, or -1 with level_name
  std::string level_name;  // name of the solver's level (when level == -1)
  // d_i, d_s [m], xi [m/s], d_inc [m]. d_inc (inclusion distance, >= d_i): pairs closer than
  // it get a damper row, not only those within d_i, so that the solver, acting on a block some
  // states old, already has a row for a pair that was beyond d_i at the block's state (default:
  // kDefaultInclusionDistance, docs/components.md).
  geometry::DamperParams damper{0.05, 0.005, 1.0, kDefaultInclusionDistance};
  // Damper rows: true ("damper_rows": "plane", default) the supporting-plane rows of
  // geometry::fillPlaneDamperRows (one row per guest vertex near the host's plane, at most
  // plane.max_rows_per_pair per pair: "max_rows_per_pair"); false ("witness") the single J_d row
  // per pair of fillDamperRows (can go below d_s where GJK's witness is not unique).
  bool plane_rows = true;
  geometry::PlaneDamperOptions plane;
  double deadline_ms = 20.0;      // stream QoS (state reader, block writer)
  double lease_ms = 50.0;
  double duration_s = 0.0;        // 0: until SIGINT/SIGTERM
};

// "2" -> level 2; "collision" -> level -1, level_name "collision".
void set_level(CollisionConfig& cfg, const std::string& text);

// "plane" -> plane_rows true, "witness" -> false; anything else throws std::invalid_argument.
void set_damper_rows(CollisionConfig& cfg, const std::string& text);

// Reads the keys present in `path`. Throws std::runtime_error naming the file and key.
void load_collision_config(const std::string& path, CollisionConfig& cfg);

// Throws std::invalid_argument, naming the key, when a setting is out of range
// (0 <= d_s < d_i <= d_inc, all finite; xi > 0, ...).
void check_collision_config(const CollisionConfig& cfg);

}  // namespace hqp::components
