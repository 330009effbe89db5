#include "damper_block.hpp"

#include <limits>

#include "hqp/geometry/kinematics.hpp"

namespace hqp::components {

DamperBlockBuilder::DamperBlockBuilder(const geometry::Model& model,
                                       const geometry::CollisionModel& collision,
                                       const geometry::DamperParams& params, BlockIdentity identity)
    : model_(model),
      collision_(collision),
      params_(params),
      identity_(std::move(identity)),
      layout_(model),
      data_(model),
      cdata_(model, collision),
      A_(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(collision.pairs.size()), model.nv)),
      lb_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(collision.pairs.size()))) {}

bool DamperBlockBuilder::build(const hqp_msgs::msg::RobotState& state,
                               hqp_msgs::msg::ConstraintBlock& out, std::string* why) {
  if (!layout_.from_message(state, q_, v_, why)) return false;
  geometry::forwardKinematics(model_, data_, q_);
  // The activation margin is d_i: pairs farther apart give no row.
  geometry::computeDistances(model_, data_, collision_, cdata_, geometry::DistanceOptions{params_.d_i});
  const int rows = geometry::fillDamperRows(cdata_, params_, A_, lb_);

  out.id(identity_.id);
  out.level(identity_.level);
  out.level_name(identity_.level_name);
  out.header(state.header());
  out.state_seq(state.seq());
  out.rows(static_cast<uint32_t>(rows));
  out.cols(static_cast<uint32_t>(model_.nv));
  out.J().resize(static_cast<size_t>(rows) * model_.nv);
  out.lb().resize(rows);
  out.ub().assign(rows, std::numeric_limits<double>::infinity());
  out.row_names().resize(rows);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < model_.nv; ++c) out.J()[static_cast<size_t>(r) * model_.nv + c] = A_(r, c);
    out.lb()[r] = lb_[r];
  }
  // Names in fillDamperRows' order: the active distances with d <= d_i, in sequence.
  int r = 0;
  for (int k = 0; k < cdata_.num_active && r < rows; ++k) {
    const geometry::PairDistance& d = cdata_.distances[k];
    if (d.distance > params_.d_i) continue;
    const geometry::CollisionPair& pair = collision_.pairs[d.pair];
    out.row_names()[r++] = collision_.bodies[pair.first].name + "|" + collision_.bodies[pair.second].name;
  }
  return true;
}

}  // namespace hqp::components
