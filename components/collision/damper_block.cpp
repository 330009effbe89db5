#include "damper_block.hpp"

#include <algorithm>
#include <limits>
#include <utility>

#include "hqp/geometry/kinematics.hpp"

namespace hqp::components {

namespace {

Eigen::Index capacity(const geometry::CollisionModel& collision, const DamperRows& rows) {
  const Eigen::Index per_pair = rows.plane ? std::max(1, rows.options.max_rows_per_pair) : 1;
  return static_cast<Eigen::Index>(collision.pairs.size()) * per_pair;
}

}  // namespace

DamperBlockBuilder::DamperBlockBuilder(const geometry::Model& model,
                                       const geometry::CollisionModel& collision,
                                       const geometry::DamperParams& params, BlockIdentity identity,
                                       DamperRows rows)
    : model_(model),
      collision_(collision),
      params_(params),
      identity_(std::move(identity)),
      rows_(rows),
      layout_(model),
      data_(model),
      cdata_(model, collision),
      A_(Eigen::MatrixXd::Zero(capacity(collision, rows), model.nv)),
      lb_(Eigen::VectorXd::Zero(capacity(collision, rows))),
      info_(static_cast<size_t>(capacity(collision, rows))) {
  spare_names_.reserve(info_.size());
}

void DamperBlockBuilder::set_row_count(std::vector<std::string>& names, int rows) {
  const size_t n = static_cast<size_t>(rows);
  // Strings of the rows that go are kept (their buffers) for the rows that come later.
  for (size_t i = n; i < names.size(); ++i) {
    if (spare_names_.size() < spare_names_.capacity()) spare_names_.push_back(std::move(names[i]));
  }
  const size_t old = names.size();
  names.resize(n);
  for (size_t i = old; i < n && !spare_names_.empty(); ++i) {
    names[i].swap(spare_names_.back());
    spare_names_.pop_back();
  }
}

bool DamperBlockBuilder::build(const hqp_msgs::msg::RobotState& state,
                               hqp_msgs::msg::ConstraintBlock& out, std::string* why) {
  if (!layout_.from_message(state, q_, v_, why)) return false;
  geometry::forwardKinematics(model_, data_, q_);
  // The activation margin is the inclusion distance (>= d_i): pairs farther apart give no row.
  // The pairs between d_i and d_inc get a looser damper row, so that a solver acting on this
  // block a few states late has a row for a pair that came within d_i meanwhile.
  geometry::computeDistances(model_, data_, collision_, cdata_, geometry::DistanceOptions{params_.inclusion()});
  active_pairs_ = 0;
  for (int k = 0; k < cdata_.num_active; ++k) active_pairs_ += cdata_.distances[k].distance <= params_.d_i;
  int rows = 0;
  if (rows_.plane) {
    rows = geometry::fillPlaneDamperRows(model_, data_, collision_, cdata_, params_, rows_.options, A_, lb_,
                                         info_.data());
  } else {
    rows = geometry::fillDamperRows(cdata_, params_, A_, lb_, info_.data());
  }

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
  set_row_count(out.row_names(), rows);
  // A_ is column-major with row_capacity() rows: read it down the columns.
  double* J = out.J().data();
  for (int c = 0; c < model_.nv; ++c) {
    const double* col = A_.col(c).data();
    for (int r = 0; r < rows; ++r) J[static_cast<size_t>(r) * model_.nv + c] = col[r];
  }
  for (int r = 0; r < rows; ++r) {
    out.lb()[r] = lb_[r];
    geometry::writeDamperRowName(out.row_names()[r], collision_, cdata_, info_[static_cast<size_t>(r)]);
  }
  return true;
}

}  // namespace hqp::components
