#include "hqp_controller/controller.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <sstream>
#include <stdexcept>

#include "hqp/geometry/kinematics.hpp"

namespace hqp::controller {

Controller::Controller(StackConfig config) : config_(std::move(config)), solver_(config_.solver) {
  try {
    model_ = std::make_unique<geometry::Model>(geometry::loadModel(config_.urdf, {config_.free_flyer, "root_joint"}));
  } catch (const std::exception& e) {
    throw ConfigError(config_.file + ": field 'robot.urdf': " + e.what());
  }
  if (!config_.srdf.empty()) {
    try {
      srdf_ = geometry::loadSrdf(config_.srdf);
    } catch (const std::exception& e) {
      throw ConfigError(config_.file + ": field 'robot.srdf': " + e.what());
    }
  }
  data_ = std::make_unique<geometry::Data>(*model_);
  q_ = model_->neutralConfiguration();

  problem_.name = config_.file;
  problem_.n = model_->nv;
  for (size_t k = 0; k < config_.levels.size(); ++k) {
    const LevelConfig& lc = config_.levels[k];
    problem_.levels.emplace_back(lc.name, model_->nv);
    segments_.emplace_back();
    for (const TaskConfig& tc : lc.tasks) {
      Segment seg;
      if (tc.type == TaskType::kExternal) {
        seg.slot = static_cast<int>(slots_.size());
        slots_.push_back({tc.block_id, tc.name, static_cast<int>(k), tc.required, tc.deadline_s, tc.max_rows});
      } else {
        tasks_.push_back(makeTask(tc, *model_, config_.srdf.empty() ? nullptr : &srdf_, config_.file, lc.name));
        seg.task = tasks_.back().get();
        for (int r = 0; r < seg.task->rows(); ++r) seg.ids.push_back(rowId(tc.name, seg.task->rowLabel(r)));
        needs_com_ = needs_com_ || tc.type == TaskType::kCom;
      }
      segments_.back().push_back(std::move(seg));
    }
  }
  std::vector<std::string> names;
  for (const geometry::Joint& j : model_->joints)
    if (j.type != geometry::JointType::kFreeFlyer) names.push_back(j.name);
  setWireJointOrder(names);
  reserveSolver();
}

Controller::~Controller() = default;

void Controller::reserveSolver() {
  // Without it the solver sizes its workspace on the first solve and grows it when a block
  // first arrives or outgrows the largest so far: measured in the 1 kHz TALOS loop, the first
  // cycle's solve took 2.95 ms and the first with the collision block 4.19 ms (offline, on a
  // recorded problem: 1.5-1.7 ms for a fresh solver's first solve, 0.16-0.20 ms once sized; the
  // sizing itself 2-3 ms, here at start-up). Blocks beyond max_rows still grow it.
  Problem capacity;
  capacity.n = problem_.n;
  long total_rows = 0;
  for (size_t k = 0; k < segments_.size(); ++k) {
    int rows = 0;
    for (const Segment& s : segments_[k])
      rows += s.task != nullptr ? s.task->rows() : std::max(0, slots_[static_cast<size_t>(s.slot)].max_rows);
    Level& L = capacity.levels.emplace_back(problem_.levels[k].name, problem_.n);
    L.A.setZero(rows, problem_.n);
    L.lb.setZero(rows);
    L.ub.setZero(rows);
    total_rows += rows;
  }
  try {
    solver_.resize(capacity);
  } catch (const std::bad_alloc&) {
    throw ConfigError(config_.file + ": the solver cannot be sized for " + std::to_string(total_rows) +
                      " rows (the tasks' rows and the external tasks' max_rows): lower max_rows");
  }
}

void Controller::setWireJointOrder(const std::vector<std::string>& names) {
  std::vector<int> to_model, to_q;
  if (model_->free_flyer)
    for (int i = 0; i < 6; ++i) to_model.push_back(model_->joints[0].idx_v + i);
  std::vector<bool> seen(model_->joints.size(), false);
  for (const std::string& n : names) {
    auto it = model_->joint_index.find(n);
    if (it == model_->joint_index.end()) throw std::invalid_argument("unknown joint '" + n + "' in the state");
    const geometry::Joint& j = model_->joints[static_cast<size_t>(it->second)];
    if (j.type == geometry::JointType::kFreeFlyer) throw std::invalid_argument("'" + n + "' is the free-flyer");
    if (seen[static_cast<size_t>(it->second)]) throw std::invalid_argument("joint '" + n + "' twice in the state");
    seen[static_cast<size_t>(it->second)] = true;
    to_model.push_back(j.idx_v);
    to_q.push_back(j.idx_q);
  }
  for (size_t i = 0; i < model_->joints.size(); ++i)
    if (!seen[i] && model_->joints[i].type != geometry::JointType::kFreeFlyer)
      throw std::invalid_argument("joint '" + model_->joints[i].name + "' missing from the state");
  wire_names_ = names;
  wire_to_model_ = std::move(to_model);
  wire_joint_to_idx_q_ = std::move(to_q);
}

void Controller::configurationFromWire(const double p[3], const double quat[4], const std::vector<double>& joints,
                                       Eigen::VectorXd& q) const {
  if (joints.size() != wire_joint_to_idx_q_.size())
    throw std::invalid_argument("state has " + std::to_string(joints.size()) + " positions for " +
                                std::to_string(wire_joint_to_idx_q_.size()) + " joints");
  // A non-finite entry would make every row of the problem non-finite: the state is refused
  // here, naming the entry, instead of the solver naming a row of the problem built from it.
  for (size_t i = 0; i < joints.size(); ++i) {
    if (std::isfinite(joints[i])) continue;
    std::ostringstream os;
    os << "state joint '" << wire_names_[i] << "' position is " << joints[i];
    throw std::invalid_argument(os.str());
  }
  q.resize(model_->nq);  // no-op once sized
  if (model_->free_flyer) {
    const int o = model_->joints[0].idx_q;
    Eigen::Vector4d c(quat[0], quat[1], quat[2], quat[3]);
    const double norm = c.norm();
    if (!std::isfinite(p[0] + p[1] + p[2]) || !(norm > 1e-6) || !std::isfinite(norm)) {
      std::ostringstream os;
      os << "state base pose is not a pose: position (" << p[0] << ", " << p[1] << ", " << p[2]
         << "), quaternion (x, y, z, w) (" << quat[0] << ", " << quat[1] << ", " << quat[2] << ", " << quat[3] << ")";
      throw std::invalid_argument(os.str());
    }
    c /= norm;  // forwardKinematics takes the quaternion as given
    for (int i = 0; i < 3; ++i) q[o + i] = p[i];
    for (int i = 0; i < 4; ++i) q[o + 3 + i] = c[i];
  }
  for (size_t i = 0; i < joints.size(); ++i) q[wire_joint_to_idx_q_[i]] = joints[i];
}

void Controller::velocityToWire(const Eigen::VectorXd& u, std::vector<double>& joint_velocities,
                                double base_twist[6]) const {
  const size_t base = model_->free_flyer ? 6 : 0;
  joint_velocities.resize(wire_to_model_.size() - base);
  for (size_t c = 0; c < base; ++c) base_twist[c] = u[wire_to_model_[c]];
  for (size_t c = base; c < wire_to_model_.size(); ++c) joint_velocities[c - base] = u[wire_to_model_[c]];
}

void Controller::setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != model_->nq) throw std::invalid_argument("configuration of size " + std::to_string(q.size()));
  q_ = q;
}

const Problem& Controller::assemble(const ExternalInput& input) {
  geometry::forwardKinematics(*model_, *data_, q_);
  if (needs_com_) geometry::centerOfMassJacobian(*model_, *data_);
  const TaskContext ctx{*model_, *data_, q_};
  if (!initial_captured_) {
    for (auto& t : tasks_) t->captureInitial(ctx);
    initial_captured_ = true;
  }
  const int n = model_->nv;
  for (size_t k = 0; k < segments_.size(); ++k) {
    Level& L = problem_.levels[k];
    int rows = 0;
    for (const Segment& s : segments_[k]) {
      if (s.task != nullptr) rows += s.task->rows();
      else if (input.slots.at(static_cast<size_t>(s.slot)) != nullptr) rows += input.slots[static_cast<size_t>(s.slot)]->rows;
    }
    for (const auto& [level, block] : input.extras)
      if (level == static_cast<int>(k)) rows += block->rows;
    if (L.rows() != rows) {  // the only allocation of a cycle: a block's row count changed
      L.A.resize(rows, n);
      L.lb.resize(rows);
      L.ub.resize(rows);
      L.row_ids.resize(static_cast<size_t>(rows));
    }
    int offset = 0;
    for (const Segment& s : segments_[k]) {
      if (s.task != nullptr) {
        const int m = s.task->rows();
        s.task->compute(ctx, L.A.middleRows(offset, m), L.lb.segment(offset, m), L.ub.segment(offset, m));
        for (int r = 0; r < m; ++r) L.row_ids[static_cast<size_t>(offset + r)] = s.ids[static_cast<size_t>(r)];
        offset += m;
      } else if (const ExternalBlock* b = input.slots[static_cast<size_t>(s.slot)]) {
        copyBlock(*b, L, offset);
        offset += b->rows;
      }
    }
    for (const auto& [level, block] : input.extras) {
      if (level != static_cast<int>(k)) continue;
      copyBlock(*block, L, offset);
      offset += block->rows;
    }
  }
  return problem_;
}

void Controller::copyBlock(const ExternalBlock& b, Level& L, int offset) {
  // Precondition: checkBlock(b, nv) passed (the tracker checks every block on arrival).
  const size_t cols = static_cast<size_t>(b.cols);
  for (int r = 0; r < b.rows; ++r) {
    const int row = offset + r;
    const double* src = b.J.data() + static_cast<size_t>(r) * cols;
    for (size_t c = 0; c < cols; ++c) L.A(row, wire_to_model_[c]) = src[c];
    L.lb[row] = b.lb[static_cast<size_t>(r)];
    L.ub[row] = b.ub[static_cast<size_t>(r)];
    L.row_ids[static_cast<size_t>(row)] =
        b.row_names.empty() ? rowId(b.id, r) : rowId(b.id, b.row_names[static_cast<size_t>(r)]);
  }
}

const Result& Controller::solve() {
  result_ = &solver_.solve(problem_);
  return *result_;
}

Task* Controller::task(const std::string& name) {
  for (auto& t : tasks_)
    if (t->name() == name) return t.get();
  return nullptr;
}

int Controller::levelOfTask(const std::string& name) const {
  for (size_t k = 0; k < config_.levels.size(); ++k)
    for (const TaskConfig& t : config_.levels[k].tasks)
      if (t.name == name) return static_cast<int>(k);
  return -1;
}

namespace {

// A target with a NaN or an infinity is refused before it reaches the task: taken, it would
// make the task's rows non-finite at every cycle, and the solver would refuse the whole
// problem (a hold) until another target came; refused, the task keeps its previous target.
void requireFinite(const std::string& task, const char* what, const double* v, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(v[i])) continue;
    std::ostringstream os;
    os << "task '" << task << "': target " << what << " entry " << i << " is " << v[i]
       << " (not finite); the previous target is kept";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

void Controller::setTarget(const std::string& name, const TargetUpdate& target) {
  Task* t = task(name);
  if (t == nullptr) throw std::invalid_argument("no built-in task '" + name + "' in the stack");
  // Only the fields the kind uses: a position target's unused orientation is not read.
  if (target.kind == TargetUpdate::kPosition || target.kind == TargetUpdate::kPose)
    requireFinite(name, "position", target.position.data(), 3);
  if (target.kind == TargetUpdate::kOrientation || target.kind == TargetUpdate::kPose)
    requireFinite(name, "orientation (quaternion x, y, z, w)", target.orientation.coeffs().data(), 4);
  if (target.kind == TargetUpdate::kValues) requireFinite(name, "values", target.values.data(), target.values.size());
  t->setTarget(target);
}

std::vector<std::string> Controller::rowLabels(int level) const {
  std::vector<std::string> out;
  for (const Segment& s : segments_.at(static_cast<size_t>(level))) {
    if (s.task == nullptr) continue;
    for (int r = 0; r < s.task->rows(); ++r) out.push_back(s.task->name() + ":" + s.task->rowLabel(r));
  }
  return out;
}

}  // namespace hqp::controller
