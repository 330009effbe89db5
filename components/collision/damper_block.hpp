// The collision constraint block: one velocity-damper row per collision pair (self pairs after
// SRDF filtering, and robot-obstacle pairs) closer than d_i:
//   J_d v >= -xi (d - d_s) / (d_i - d_s),   ub = +inf,
// over the solver's v (cols = nv), named "bodyA|bodyB". Built from a RobotState; no DDS here.
#pragma once

#include <Eigen/Core>
#include <string>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/data.hpp"
#include "hqp/geometry/distance.hpp"
#include "hqp/geometry/model.hpp"
#include "hqp_msgs/msg/ConstraintBlock.h"
#include "state_layout.hpp"

namespace hqp::components {

struct BlockIdentity {
  std::string id;
  int level = -1;
  std::string level_name;
};

class DamperBlockBuilder {
 public:
  // model and collision must outlive the builder; collision is complete (obstacles added).
  DamperBlockBuilder(const geometry::Model& model, const geometry::CollisionModel& collision,
                     const geometry::DamperParams& params, BlockIdentity identity);

  // Fills `out` (id, level, header = the state's, state_seq, rows, J, lb, ub, row_names) from
  // the state. False, with *why, when the state does not fit the model (out untouched).
  bool build(const hqp_msgs::msg::RobotState& state, hqp_msgs::msg::ConstraintBlock& out, std::string* why);

  int pair_count() const { return static_cast<int>(collision_.pairs.size()); }
  // Pairs that passed the broad phase in the last build (FCL was run on them).
  int narrow_phase_pairs() const { return cdata_.num_narrow_phase; }

 private:
  const geometry::Model& model_;
  const geometry::CollisionModel& collision_;
  geometry::DamperParams params_;
  BlockIdentity identity_;
  StateLayout layout_;
  geometry::Data data_;
  geometry::CollisionData cdata_;
  Eigen::VectorXd q_, v_;
  Eigen::MatrixXd A_;  // pairs x nv, sized once
  Eigen::VectorXd lb_;
};

}  // namespace hqp::components
