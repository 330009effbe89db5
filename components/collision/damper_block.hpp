// The collision constraint block: velocity-damper rows of the collision pairs (self pairs after
// SRDF filtering, and robot-obstacle pairs) closer than the inclusion distance d_inc >= d_i
// (DamperParams::inclusion(); same formula, a looser bound between d_i and d_inc), over the
// solver's v (cols = nv), ub = +inf. Two kinds of rows (DamperRows):
//  - plane (default): geometry::fillPlaneDamperRows, one row per vertex of the guest body near
//    the supporting plane of the host body (at most max_rows_per_pair per pair, the closest
//    first), n^T (J_host(y) - J_guest(y)) v >= -xi (g - d_s) / (d_i - d_s), g the vertex's gap to
//    the plane; a round guest or a penetrating pair gives its witness row. Named
//    "bodyA|bodyB:<g>v<k>" (vertex k of body g = 1 (A) or 2 (B)), the witness row "bodyA|bodyB".
//  - witness: geometry::fillDamperRows, one row J_d v >= -xi (d - d_s) / (d_i - d_s) per pair,
//    named "bodyA|bodyB".
// A row's name (the solver's row id) names the same pair and vertex in every block, whatever
// other rows come and go. Built from a RobotState; no DDS here. Once the message's buffers have
// grown to the largest block seen, build() does not allocate (the names are written in place,
// and the strings of rows that disappear are kept for later rows).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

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

struct DamperRows {
  bool plane = true;                   // false: one witness (J_d) row per pair
  geometry::PlaneDamperOptions options;  // plane rows: max_rows_per_pair, feature_tolerance
};

class DamperBlockBuilder {
 public:
  // model and collision must outlive the builder; collision is complete (obstacles added).
  DamperBlockBuilder(const geometry::Model& model, const geometry::CollisionModel& collision,
                     const geometry::DamperParams& params, BlockIdentity identity, DamperRows rows = {});

  // Fills `out` (id, level, header = the state's, state_seq, rows, J, lb, ub, row_names) from
  // the state. False, with *why, when the state does not fit the model (out untouched).
  bool build(const hqp_msgs::msg::RobotState& state, hqp_msgs::msg::ConstraintBlock& out, std::string* why);

  int pair_count() const { return static_cast<int>(collision_.pairs.size()); }
  // Most rows a block can have: pairs x max_rows_per_pair (plane rows) or pairs (witness rows).
  int row_capacity() const { return static_cast<int>(A_.rows()); }
  // Pairs that passed the broad phase in the last build (FCL was run on them).
  int narrow_phase_pairs() const { return cdata_.num_narrow_phase; }
  // Pairs with d <= d_i in the last build.
  int active_pairs() const { return active_pairs_; }
  // Pairs with d <= d_inc in the last build (those with a row; active_pairs() of them within d_i).
  int included_pairs() const { return cdata_.num_active; }
  // Since construction: separated distances whose libccd answer failed its plane-bound check and
  // were recomputed by the certified GJK, and distances left uncertified (a conservative bound).
  int recomputed_distances() const { return cdata_.num_recomputed; }
  int uncertified_distances() const { return cdata_.num_uncertified; }

 private:
  void set_row_count(std::vector<std::string>& names, int rows);

  const geometry::Model& model_;
  const geometry::CollisionModel& collision_;
  geometry::DamperParams params_;
  BlockIdentity identity_;
  DamperRows rows_;
  StateLayout layout_;
  geometry::Data data_;
  geometry::CollisionData cdata_;
  Eigen::VectorXd q_, v_;
  Eigen::MatrixXd A_;  // row_capacity() x nv, sized once
  Eigen::VectorXd lb_;
  std::vector<geometry::PlaneRowInfo> info_;  // row_capacity() entries
  std::vector<std::string> spare_names_;      // strings of rows gone, capacity kept (reserved)
  int active_pairs_ = 0;
};

}  // namespace hqp::components
