#include "paper_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "hqp/baselines.hpp"
#include "hqp_cli/parse.hpp"
#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/kinematics.hpp"
#include "hqp/geometry/model.hpp"
#include "hqp/geometry/srdf.hpp"
#include "hqp/hcod_solver.hpp"
#include "hqp_controller/controller.hpp"

namespace hqp::paper {

using nlohmann::json;
namespace fs = std::filesystem;

const char* const kStageSeries[4] = {"scratch", "stage", "warm", "cascade"};

const char* toString(SolverMode m) {
  switch (m) {
    case SolverMode::kWarm: return "warm";
    case SolverMode::kStage: return "stage";
    case SolverMode::kScratch: return "scratch";
    case SolverMode::kCascade: return "cascade";
  }
  return "?";
}

SolverMode solverModeFromString(const std::string& s) {
  if (s == "warm") return SolverMode::kWarm;
  if (s == "stage") return SolverMode::kStage;
  if (s == "scratch") return SolverMode::kScratch;
  if (s == "cascade") return SolverMode::kCascade;
  throw std::invalid_argument("unknown solver mode '" + s + "' (warm, stage, scratch, cascade)");
}

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& where, const std::string& what) {
  throw std::runtime_error(file + ": " + where + ": " + what);
}

std::vector<double> numbers(const json& v, size_t n, const std::string& file, const std::string& where) {
  if (!v.is_array() || v.size() != n) fail(file, where, "expected an array of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const json& x : v) {
    if (!x.is_number()) fail(file, where, "expected numbers");
    out.push_back(x.get<double>());
  }
  return out;
}

/// A whole number in [lo, hi] (a count, a step): read with get<int>, 2.5 became 2 and 1e30 was
/// undefined.
int wholeField(const json& v, int lo, int hi, const std::string& file, const std::string& where) {
  if (!v.is_number()) fail(file, where, "expected a number, got " + v.dump());
  const double d = v.get<double>();
  const std::string problem = hqp::cli::whole_problem(d, lo, hi);
  if (!problem.empty()) fail(file, where, problem);
  return static_cast<int>(d);
}

void checkKeys(const json& obj, std::initializer_list<const char*> keys, const std::string& file,
               const std::string& where) {
  if (!obj.is_object()) fail(file, where, "expected an object");
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool known = false;
    for (const char* k : keys) known = known || it.key() == k;
    if (!known) fail(file, where, "unknown field '" + it.key() + "'");
  }
}

SolverOptions optionsFor(SolverOptions base, SolverMode m) {
  base.level_warm_start = m != SolverMode::kScratch;
  base.time_warm_start = m == SolverMode::kWarm;
  base.time_breakdown = true;  // the records' decomposition / active search / warm start columns
  return base;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

bool startsWithAny(const std::string& s, const std::vector<std::string>& prefixes) {
  for (const std::string& p : prefixes)
    if (s.compare(0, p.size(), p) == 0) return true;
  return false;
}

/// The scenario of a parsed file (loadScenario names the file in every error).
Scenario scenarioFrom(const json& j, const std::string& path) {
  checkKeys(j, {"comment", "stack", "initial_posture", "steps", "control_period", "hand_task", "targets",
                "self_collision"},
            path, "top level");
  Scenario s;
  s.file = path;
  const fs::path dir = fs::path(path).parent_path();
  if (!j.contains("stack") || !j["stack"].is_string()) fail(path, "field 'stack'", "expected a stack file path");
  s.stack_file = (dir / j["stack"].get<std::string>()).lexically_normal().string();
  s.stack = controller::loadStackConfig(s.stack_file);
  if (j.contains("initial_posture")) s.initial_posture = j["initial_posture"].get<std::string>();
  if (j.contains("steps")) s.steps = wholeField(j["steps"], 1, 100000000, path, "field 'steps'");
  if (j.contains("control_period")) {
    const double old_period = s.stack.control_period;
    s.stack.control_period = j["control_period"].get<double>();
    if (!(s.stack.control_period > 0)) fail(path, "field 'control_period'", "must be > 0");
    // Joint-limit tasks that took the stack's period (no explicit dt) take the new one.
    for (auto& level : s.stack.levels)
      for (auto& t : level.tasks)
        if (t.type == controller::TaskType::kJointLimits && t.dt == old_period) t.dt = s.stack.control_period;
  }
  if (j.contains("hand_task")) s.hand_task = j["hand_task"].get<std::string>();
  if (j.contains("targets")) {
    if (!j["targets"].is_array()) fail(path, "field 'targets'", "expected an array");
    for (size_t i = 0; i < j["targets"].size(); ++i) {
      const json& t = j["targets"][i];
      const std::string where = "targets[" + std::to_string(i) + "]";
      checkKeys(t, {"comment", "step", "task", "position", "quaternion"}, path, where);
      TargetEvent e;
      if (!t.contains("step") || !t.contains("task")) fail(path, where, "needs 'step' and 'task'");
      e.step = wholeField(t["step"], 0, 100000000, path, where + " field 'step'");
      e.task = t["task"].get<std::string>();
      const bool pos = t.contains("position"), ori = t.contains("quaternion");
      if (!pos && !ori) fail(path, where, "needs 'position' and/or 'quaternion'");
      e.update.kind = pos && ori ? controller::TargetUpdate::kPose
                                 : (pos ? controller::TargetUpdate::kPosition : controller::TargetUpdate::kOrientation);
      if (pos) {
        const auto p = numbers(t["position"], 3, path, where + " field 'position'");
        e.update.position = Eigen::Vector3d(p[0], p[1], p[2]);
      }
      if (ori) {
        const auto qv = numbers(t["quaternion"], 4, path, where + " field 'quaternion'");
        e.update.orientation = Eigen::Quaterniond(qv[3], qv[0], qv[1], qv[2]).normalized();
      }
      s.targets.push_back(e);
    }
  }
  if (j.contains("self_collision")) {
    const json& c = j["self_collision"];
    checkKeys(c, {"comment", "task", "d_i", "d_s", "xi", "d_inc", "log_margin", "watch", "exclude_within",
                  "damper_rows", "max_rows_per_pair"},
              path, "self_collision");
    s.collision.enabled = true;
    if (c.contains("task")) s.collision.task = c["task"].get<std::string>();
    if (c.contains("d_i")) s.collision.params.d_i = c["d_i"].get<double>();
    if (c.contains("d_s")) s.collision.params.d_s = c["d_s"].get<double>();
    if (c.contains("xi")) s.collision.params.xi = c["xi"].get<double>();
    if (c.contains("d_inc")) s.collision.params.d_inc = c["d_inc"].get<double>();
    if (!(s.collision.params.d_inc >= 0.0 && std::isfinite(s.collision.params.d_inc)))
      fail(path, "self_collision field 'd_inc'", "must be a finite distance >= 0 (m)");
    if (c.contains("log_margin")) s.collision.log_margin = c["log_margin"].get<double>();
    if (c.contains("watch")) s.collision.watch = c["watch"].get<std::vector<std::string>>();
    if (c.contains("exclude_within"))
      s.collision.exclude_within = c["exclude_within"].get<std::vector<std::string>>();
    if (c.contains("damper_rows")) {
      const std::string rows = c["damper_rows"].get<std::string>();
      if (rows != "plane" && rows != "witness")
        fail(path, "self_collision field 'damper_rows'", "expected \"plane\" or \"witness\"");
      s.collision.plane_rows = rows == "plane";
    }
    if (c.contains("max_rows_per_pair"))
      s.collision.plane.max_rows_per_pair =
          wholeField(c["max_rows_per_pair"], 1, 1000, path, "self_collision field 'max_rows_per_pair'");
    if (!(s.collision.params.d_s < s.collision.params.d_i)) fail(path, "self_collision", "needs d_s < d_i");
  }
  return s;
}

}  // namespace

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  // A field of the wrong type ("steps": "x") escaped as the JSON library's type_error,
  // without the file's name.
  try {
    return scenarioFrom(j, path);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

RunOutput runScenario(const Scenario& scenario, const RunOptions& options) {
  controller::StackConfig cfg = scenario.stack;
  const SolverOptions base_options = cfg.solver;
  cfg.solver = optionsFor(base_options, options.mode);
  controller::Controller c(cfg);
  const geometry::Model& model = c.model();
  const int nv = model.nv;
  const int K = c.levelCount();
  const double dt = cfg.control_period;
  const int steps = options.steps > 0 ? options.steps : scenario.steps;

  const geometry::Srdf srdf = geometry::loadSrdf(cfg.srdf);
  Eigen::VectorXd q = geometry::groupStateConfiguration(model, srdf, scenario.initial_posture);

  RunOutput out;
  for (const auto& level : cfg.levels) {
    out.level_names.push_back(level.name);
    for (const auto& t : level.tasks)
      if (t.type != controller::TaskType::kJointLimits && t.type != controller::TaskType::kVelocity &&
          t.type != controller::TaskType::kExternal)
        out.task_names.push_back(t.name);
  }
  for (size_t i = 0; i < out.task_names.size(); ++i)
    if (out.task_names[i] == scenario.hand_task) out.hand_index = static_cast<int>(i);
  out.hand_task = scenario.hand_task;
  for (const auto& jt : model.joints) {
    if (jt.type == geometry::JointType::kFreeFlyer) continue;
    out.joint_names.push_back(jt.name);
    out.joint_idx_q.push_back(jt.idx_q);
    out.joint_min.push_back(jt.q_min);
    out.joint_max.push_back(jt.q_max);
  }
  std::vector<std::vector<std::string>> labels(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) labels[static_cast<size_t>(k)] = c.rowLabels(k);

  // Self-collision dampers.
  std::unique_ptr<geometry::CollisionModel> coll;
  std::unique_ptr<geometry::CollisionData> cdata;
  std::unique_ptr<geometry::Data> gdata;
  std::vector<char> watched;
  Eigen::MatrixXd damper_A;
  Eigen::VectorXd damper_lb;
  std::vector<geometry::PlaneRowInfo> damper_info;
  controller::ExternalBlock block;
  controller::ExternalInput input;
  input.slots.assign(c.externals().size(), nullptr);
  int slot = -1;
  if (scenario.collision.enabled) {
    for (size_t i = 0; i < c.externals().size(); ++i)
      if (c.externals()[i].task == scenario.collision.task) slot = static_cast<int>(i);
    coll = std::make_unique<geometry::CollisionModel>(geometry::loadCollisionModel(model, cfg.urdf));
    geometry::removeDisabledPairs(model, *coll, srdf);
    auto excluded = [&](const geometry::CollisionPair& p) {
      const auto& a = coll->bodies[static_cast<size_t>(p.first)];
      const auto& b = coll->bodies[static_cast<size_t>(p.second)];
      if (a.joint == b.joint) return true;
      for (const std::string& pre : scenario.collision.exclude_within)
        if (a.name.compare(0, pre.size(), pre) == 0 && b.name.compare(0, pre.size(), pre) == 0) return true;
      return false;
    };
    coll->pairs.erase(std::remove_if(coll->pairs.begin(), coll->pairs.end(), excluded), coll->pairs.end());
    cdata = std::make_unique<geometry::CollisionData>(model, *coll);
    gdata = std::make_unique<geometry::Data>(model);
    for (const auto& p : coll->pairs)
      watched.push_back(startsWithAny(coll->bodies[static_cast<size_t>(p.first)].name, scenario.collision.watch) ||
                        startsWithAny(coll->bodies[static_cast<size_t>(p.second)].name, scenario.collision.watch));
    const int per_pair = scenario.collision.plane_rows ? std::max(1, scenario.collision.plane.max_rows_per_pair) : 1;
    const Eigen::Index capacity = static_cast<Eigen::Index>(coll->pairs.size()) * per_pair;
    damper_A.setZero(capacity, nv);
    damper_lb.setZero(capacity);
    damper_info.resize(static_cast<size_t>(capacity));
    block.id = slot >= 0 ? c.externals()[static_cast<size_t>(slot)].id : scenario.collision.task;
    block.cols = nv;
  }
  const std::vector<int>& w2m = c.wireToModel();

  // Fig. 1: the stack truncated to its first k levels, solved by every variant.
  std::vector<Problem> stage_problems;
  std::vector<std::unique_ptr<HlspSolver>> stage_solvers;  // [m * K + k]
  if (options.stage_costs) {
    stage_problems.resize(static_cast<size_t>(K));
    for (int m = 0; m < 4; ++m)
      for (int k = 0; k < K; ++k) {
        if (m == 3) stage_solvers.push_back(std::make_unique<CascadeSolver>(base_options));
        else
          stage_solvers.push_back(std::make_unique<HcodSolver>(
              optionsFor(base_options, m == 0 ? SolverMode::kScratch : (m == 1 ? SolverMode::kStage : SolverMode::kWarm))));
      }
  }
  Problem equality_problem;
  HcodSolver equality_hcod(base_options);
  SvdRecursionSolver equality_svd(base_options);
  CodRecursionSolver equality_cod(base_options);
  CascadeSolver cascade(base_options);
  HcodSolver cold(optionsFor(base_options, SolverMode::kStage));  // compare_cold: no time warm start

  size_t next_target = 0;
  // Events by step, file order kept for equal steps. (Sorted through indices: std::stable_sort's
  // temporary buffer is not aligned for the Eigen members of TargetEvent.)
  std::vector<size_t> order(scenario.targets.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return scenario.targets[a].step < scenario.targets[b].step; });
  std::vector<TargetEvent> targets;
  for (size_t i : order) targets.push_back(scenario.targets[i]);
  out.steps.reserve(static_cast<size_t>(steps));

  for (int step = 0; step < steps; ++step) {
    while (next_target < targets.size() && targets[next_target].step <= step) {
      c.setTarget(targets[next_target].task, targets[next_target].update);
      ++next_target;
    }
    StepRecord rec;
    rec.step = step;
    rec.t = step * dt;
    if (options.keep_q) rec.q = q;
    c.setConfiguration(q);

    if (coll) {
      const geometry::DamperParams& dp = scenario.collision.params;
      geometry::forwardKinematics(model, *gdata, q);
      geometry::computeDistances(model, *gdata, *coll, *cdata,
                                 geometry::DistanceOptions{std::max(dp.inclusion(), scenario.collision.log_margin)});
      rec.min_distance = rec.min_distance_watch = scenario.collision.log_margin;
      for (int i = 0; i < cdata->num_active; ++i) {
        const geometry::PairDistance& d = cdata->distances[static_cast<size_t>(i)];
        rec.min_distance = std::min(rec.min_distance, d.distance);
        if (watched[static_cast<size_t>(d.pair)]) rec.min_distance_watch = std::min(rec.min_distance_watch, d.distance);
      }
      // Supporting-plane rows (several per pair where the closest features are not unique,
      // geometry/distance.hpp), or the single witness row per pair (damper_rows "witness").
      const int rows = scenario.collision.plane_rows
                           ? geometry::fillPlaneDamperRows(model, *gdata, *coll, *cdata, dp, scenario.collision.plane,
                                                           damper_A, damper_lb, damper_info.data())
                           : geometry::fillDamperRows(*cdata, dp, damper_A, damper_lb, damper_info.data());
      rec.collision_rows = rows;
      block.rows = rows;
      block.J.resize(static_cast<size_t>(rows) * static_cast<size_t>(nv));
      block.lb.resize(static_cast<size_t>(rows));
      block.ub.assign(static_cast<size_t>(rows), kInf);
      block.row_names.resize(static_cast<size_t>(rows));
      for (int r = 0; r < rows; ++r) {
        for (int col = 0; col < nv; ++col)
          block.J[static_cast<size_t>(r * nv + col)] = damper_A(r, w2m[static_cast<size_t>(col)]);
        block.lb[static_cast<size_t>(r)] = damper_lb[r];
      }
      // Row names, stable across steps (the time warm start), as the collision process's.
      for (int r = 0; r < rows; ++r)
        geometry::writeDamperRowName(block.row_names[static_cast<size_t>(r)], *coll, *cdata,
                                     damper_info[static_cast<size_t>(r)]);
      if (slot >= 0) input.slots[static_cast<size_t>(slot)] = &block;
    }

    const Problem& p = c.assemble(input);
    if (options.on_problem) options.on_problem(step, p);
    for (const std::string& name : out.task_names) rec.task_error.push_back(c.task(name)->error().norm());
    if (out.hand_index >= 0) {
      const controller::Task* hand = c.task(scenario.hand_task);
      const Eigen::VectorXd& e = hand->error();
      double pos = 0, rot = 0;
      for (size_t i = 0; i < hand->config().axes.size() && static_cast<Eigen::Index>(i) < e.size(); ++i)
        (hand->config().axes[i] < 3 ? pos : rot) += e[static_cast<Eigen::Index>(i)] * e[static_cast<Eigen::Index>(i)];
      rec.hand_position_error = std::sqrt(pos);
      rec.hand_orientation_error = std::sqrt(rot);
    }

    const auto t0 = std::chrono::steady_clock::now();
    const Result& r = options.mode == SolverMode::kCascade ? cascade.solve(p) : c.solve();
    rec.wall_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    rec.status = r.status;
    rec.iterations = r.iterations;
    rec.timings = r.timings;
    std::ostringstream act;
    for (int k = 0; k < K && k < static_cast<int>(r.w.size()); ++k) {
      rec.slack.push_back(r.w[static_cast<size_t>(k)].norm());
      for (const ActiveRow& a : r.active[static_cast<size_t>(k)]) {
        if (a.side == BoundSide::Equality || p.levels[static_cast<size_t>(k)].isEquality(a.row)) continue;
        ++rec.active_inequalities;
        const auto& lab = labels[static_cast<size_t>(k)];
        act << (rec.active_inequalities > 1 ? " " : "") << k << ':'
            << (a.row < static_cast<int>(lab.size()) ? lab[static_cast<size_t>(a.row)]
                                                     : (k == 0 || lab.empty() ? "" : "ext") + std::to_string(a.row))
            << ':' << (a.side == BoundSide::Lower ? 'l' : 'u');
      }
    }
    rec.active_rows = act.str();

    if (options.stage_costs) {
      for (int k = 0; k < K; ++k) {
        Problem& sp = stage_problems[static_cast<size_t>(k)];
        sp.n = p.n;
        sp.levels.resize(static_cast<size_t>(k + 1));
        for (int l = 0; l <= k; ++l) sp.levels[static_cast<size_t>(l)] = p.levels[static_cast<size_t>(l)];
      }
      rec.stage_us.assign(static_cast<size_t>(4 * K), 0.0);
      rec.stage_warm_us.assign(static_cast<size_t>(K), 0.0);
      for (int m = 0; m < 4; ++m)
        for (int k = 0; k < K; ++k) {
          const Result& sr = stage_solvers[static_cast<size_t>(m * K + k)]->solve(stage_problems[static_cast<size_t>(k)]);
          rec.stage_us[static_cast<size_t>(m * K + k)] = sr.timings.total_us;
          if (m == 2) rec.stage_warm_us[static_cast<size_t>(k)] = sr.timings.warm_start_us;
        }
    }
    if (options.equality_costs) {
      equality_problem.n = p.n;
      equality_problem.levels.clear();
      for (const Level& L : p.levels) {
        bool eq = L.rows() > 0;
        for (int i = 0; i < L.rows() && eq; ++i) eq = L.isEquality(i);
        if (eq) equality_problem.levels.push_back(L);
      }
      HlspSolver* solvers[3] = {&equality_hcod, &equality_svd, &equality_cod};
      for (HlspSolver* s : solvers) {
        const auto e0 = std::chrono::steady_clock::now();
        s->solve(equality_problem);
        rec.equality_us.push_back(
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - e0).count());
      }
    }

    if (options.compare_cold) {
      const Result& rc = cold.solve(p);
      rec.cold_du = (rc.u - r.u).cwiseAbs().maxCoeff();
      for (size_t k = 0; k + 1 < rc.w.size(); ++k)
        if (rc.w[k].size() > 0) rec.cold_dw = std::max(rec.cold_dw, (rc.w[k] - r.w[k]).cwiseAbs().maxCoeff());
    }
    geometry::integrate(model, q, r.u, dt, q);
    for (size_t i = 0; i < out.joint_idx_q.size(); ++i) {
      const double v = q[out.joint_idx_q[i]];
      rec.max_limit_excess = std::max({rec.max_limit_excess, v - out.joint_max[i], out.joint_min[i] - v});
    }
    out.steps.push_back(std::move(rec));
  }
  out.final_q = q;
  c.setConfiguration(q);
  c.assemble(input);
  if (out.hand_index >= 0) out.final_hand_error = c.task(scenario.hand_task)->error().norm();
  return out;
}

std::string writeOutputs(const Scenario& scenario, const RunOptions& options, const RunOutput& out,
                         const std::string& dir) {
  fs::create_directories(dir);
  {
    std::ofstream f(dir + "/steps.csv");
    f << std::setprecision(10);
    f << "step,t,status,iterations,total_us,decomposition_us,active_search_us,warm_start_us,wall_us,"
         "active_ineq,collision_rows,dmin,dmin_watch,limit_excess,e_hand_pos,e_hand_rot";
    for (const auto& n : out.task_names) f << ",e_" << n;
    for (const auto& n : out.level_names) f << ",w_" << n;
    for (const auto& n : out.joint_names) f << ",qn_" << n;
    const int nq = out.steps.empty() ? 0 : static_cast<int>(out.steps[0].q.size());
    for (int i = 0; i < nq; ++i) f << ",q" << i;
    const size_t ns = out.steps.empty() ? 0 : out.steps[0].stage_us.size();
    const size_t K = out.level_names.size();
    for (size_t i = 0; i < ns; ++i) f << ",c_" << kStageSeries[i / K] << '_' << i % K + 1;
    for (size_t i = 0; i < (ns ? K : 0); ++i) f << ",c_warmws_" << i + 1;
    const size_t ne = out.steps.empty() ? 0 : out.steps[0].equality_us.size();
    const char* eq_names[3] = {"eq_hcod", "eq_svd", "eq_cod"};
    for (size_t i = 0; i < ne && i < 3; ++i) f << ',' << eq_names[i];
    f << ",active_rows\n";
    for (const StepRecord& r : out.steps) {
      f << r.step << ',' << r.t << ',' << toString(r.status) << ',' << r.iterations << ',' << r.timings.total_us << ','
        << r.timings.decomposition_us << ',' << r.timings.active_search_us << ',' << r.timings.warm_start_us << ','
        << r.wall_us << ',' << r.active_inequalities << ',' << r.collision_rows << ',' << r.min_distance << ','
        << r.min_distance_watch << ',' << r.max_limit_excess << ',' << r.hand_position_error << ','
        << r.hand_orientation_error;
      for (double e : r.task_error) f << ',' << e;
      for (double w : r.slack) f << ',' << w;
      for (size_t i = 0; i < out.joint_idx_q.size(); ++i) {
        const double lo = out.joint_min[i], hi = out.joint_max[i];
        const double v = r.q.size() ? r.q[out.joint_idx_q[i]] : 0;
        f << ',' << (hi - lo < 1e100 ? 2 * (v - lo) / (hi - lo) - 1 : 0.0);
      }
      for (int i = 0; i < r.q.size(); ++i) f << ',' << r.q[i];
      for (double x : r.stage_us) f << ',' << x;
      for (double x : r.stage_warm_us) f << ',' << x;
      for (double x : r.equality_us) f << ',' << x;
      f << ",\"" << r.active_rows << "\"\n";
    }
  }

  json s;
  s["scenario"] = scenario.file;
  s["stack"] = scenario.stack_file;
  s["mode"] = toString(options.mode);
  s["steps"] = out.steps.size();
  s["control_period"] = scenario.stack.control_period;
  std::vector<double> tot, wall, it;
  double worst_excess = 0, dmin = 1e9, dmin_watch = 1e9;
  int not_optimal = 0;
  for (const StepRecord& r : out.steps) {
    tot.push_back(r.timings.total_us);
    wall.push_back(r.wall_us);
    it.push_back(r.iterations);
    worst_excess = std::max(worst_excess, r.max_limit_excess);
    if (scenario.collision.enabled) {
      dmin = std::min(dmin, r.min_distance);
      dmin_watch = std::min(dmin_watch, r.min_distance_watch);
    }
    not_optimal += r.status != Status::Optimal;
  }
  s["solve_us"] = {{"median", median(tot)}, {"p90", quantile(tot, 0.9)}, {"p99", quantile(tot, 0.99)},
                   {"max", quantile(tot, 1.0)}, {"mean_iterations", 0.0}};
  double sum_it = 0;
  for (double x : it) sum_it += x;
  s["solve_us"]["mean_iterations"] = it.empty() ? 0 : sum_it / static_cast<double>(it.size());
  s["wall_us_median"] = median(wall);
  s["not_optimal_steps"] = not_optimal;
  s["max_joint_limit_excess"] = worst_excess;
  s["final_hand_error"] = out.final_hand_error;
  if (scenario.collision.enabled) {
    s["min_distance"] = dmin;
    s["min_distance_watch"] = dmin_watch;
    s["d_s"] = scenario.collision.params.d_s;
  }

  const int K = static_cast<int>(out.level_names.size());
  if (options.stage_costs && !out.steps.empty() && !out.steps[0].stage_us.empty()) {
    // Median of the cumulative cost of the stack truncated to k levels, per variant; the cost of
    // stage k is the difference of consecutive medians (Fig. 1's bars).
    std::ofstream f(dir + "/fig1.dat");
    f << "# stage level scratch_ms stage2stage_ms warm_ws_ms warm_descent_ms cascade_ms"
         "  (cost of the stage = median cumulative(k) - median cumulative(k-1); cumulative medians in summary.json)\n";
    json cum = json::object();
    double prev[4] = {0, 0, 0, 0}, prev_ws = 0;
    for (int k = 0; k < K; ++k) {
      double med[4];
      for (int m = 0; m < 4; ++m) {
        std::vector<double> v;
        for (const StepRecord& r : out.steps) v.push_back(r.stage_us[static_cast<size_t>(m * K + k)]);
        med[m] = median(v);
        cum[kStageSeries[m]].push_back(med[m]);
      }
      std::vector<double> ws;
      for (const StepRecord& r : out.steps) ws.push_back(r.stage_warm_us[static_cast<size_t>(k)]);
      const double med_ws = median(ws);
      cum["warm_start_part"].push_back(med_ws);
      auto inc = [](double a, double b) { return std::max(0.0, a - b) / 1000.0; };
      const double warm_inc = inc(med[2], prev[2]);
      const double ws_inc = std::min(warm_inc, inc(med_ws, prev_ws));
      f << k + 1 << ' ' << out.level_names[static_cast<size_t>(k)] << ' ' << inc(med[0], prev[0]) << ' '
        << inc(med[1], prev[1]) << ' ' << ws_inc << ' ' << warm_inc - ws_inc << ' ' << inc(med[3], prev[3]) << '\n';
      for (int m = 0; m < 4; ++m) prev[m] = med[m];
      prev_ws = med_ws;
    }
    s["stage_cumulative_median_us"] = cum;
    s["stage_levels"] = out.level_names;
  }
  if (options.equality_costs && !out.steps.empty() && out.steps[0].equality_us.size() == 3) {
    const char* names[3] = {"hcod", "svd", "cod"};
    for (int m = 0; m < 3; ++m) {
      std::vector<double> v;
      for (const StepRecord& r : out.steps) v.push_back(r.equality_us[static_cast<size_t>(m)]);
      s["equality_only_us"][names[m]] = {{"median", median(v)}, {"p99", quantile(v, 0.99)}};
    }
  }
  std::ofstream(dir + "/summary.json") << s.dump(2) << '\n';
  return s.dump(2);
}

}  // namespace hqp::paper
