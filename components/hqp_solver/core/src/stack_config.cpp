// JSON -> StackConfig. Every error names the file, the level, the task and the field, because
// a stack file is edited by hand and a bare "type error" would leave the user searching.
#include "hqp_controller/stack_config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "hqp_cli/parse.hpp"

namespace hqp::controller {

using nlohmann::json;

const char* toString(TaskType t) {
  switch (t) {
    case TaskType::kPosition: return "position";
    case TaskType::kOrientation: return "orientation";
    case TaskType::kPose: return "pose";
    case TaskType::kCom: return "com";
    case TaskType::kPosture: return "posture";
    case TaskType::kJointLimits: return "joint_limits";
    case TaskType::kVelocity: return "velocity";
    case TaskType::kExternal: return "external";
  }
  return "?";
}

int StackConfig::levelIndex(const std::string& level_name) const {
  for (size_t i = 0; i < levels.size(); ++i)
    if (levels[i].name == level_name) return static_cast<int>(i);
  return -1;
}

namespace {

// Where in the file an error is: built up as parsing descends.
struct Where {
  std::string file;
  std::string level;
  std::string task;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    std::ostringstream os;
    os << file << ":";
    if (!level.empty()) os << " level '" << level << "'";
    if (!task.empty()) os << " task '" << task << "'";
    if (!field.empty()) os << " field '" << field << "'";
    os << (level.empty() && task.empty() && field.empty() ? " " : ": ") << what;
    throw ConfigError(os.str());
  }
};

const json* find(const json& obj, const char* key) {
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

double number(const json& obj, const char* key, double fallback, const Where& at) {
  const json* v = find(obj, key);
  if (v == nullptr) return fallback;
  if (!v->is_number()) at.fail(key, "expected a number, got " + v->dump());
  return v->get<double>();
}

/// A whole number in [lo, hi] (a count): read as an int, 2.5 became 2 and 1e30 was undefined.
int whole(const json& obj, const char* key, int fallback, int lo, int hi, const Where& at) {
  const double v = number(obj, key, fallback, at);
  const std::string problem = cli::whole_problem(v, lo, hi);
  if (!problem.empty()) at.fail(key, problem);
  return static_cast<int>(v);
}

/// A duration given in ms, in seconds; outside `range` (ms) refused: a negative wait or
/// deadline was taken as it came.
double seconds(const json& obj, const char* key, double fallback_ms, const cli::Interval& range, const Where& at,
               const std::string& field) {
  const double ms = number(obj, key, fallback_ms, at);
  const std::string problem = cli::range_problem(ms, range);
  if (!problem.empty()) at.fail(field, problem);
  return ms * 1e-3;
}

/// A key of `obj` not in `keys` is refused (a typo must not pass silently); `object` prefixes
/// the field in the message ("solver.compute_multiplier").
void onlyKeys(const json& obj, const std::string& object, std::initializer_list<const char*> keys, const Where& at) {
  // Not an object ("solver": 5): its "keys" would be read from a number's iterator.
  if (!obj.is_object()) at.fail(object, "expected an object, got " + obj.dump());
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool known = it.key() == "comment";
    for (const char* k : keys) known = known || it.key() == k;
    if (!known) at.fail((object.empty() ? "" : object + ".") + it.key(), "not a field of the stack file's " +
                                                                           (object.empty() ? std::string("top level") : object));
  }
}

bool boolean(const json& obj, const char* key, bool fallback, const Where& at) {
  const json* v = find(obj, key);
  if (v == nullptr) return fallback;
  if (!v->is_boolean()) at.fail(key, "expected true or false, got " + v->dump());
  return v->get<bool>();
}

std::string text(const json& obj, const char* key, const Where& at, const char* fallback = nullptr) {
  const json* v = find(obj, key);
  if (v == nullptr) {
    if (fallback == nullptr) at.fail(key, "missing");
    return fallback;
  }
  if (!v->is_string()) at.fail(key, "expected a string, got " + v->dump());
  return v->get<std::string>();
}

std::vector<std::string> strings(const json& obj, const char* key, const Where& at) {
  std::vector<std::string> out;
  const json* v = find(obj, key);
  if (v == nullptr) return out;
  if (!v->is_array()) at.fail(key, "expected an array of strings, got " + v->dump());
  for (const json& e : *v) {
    if (!e.is_string()) at.fail(key, "expected an array of strings, got " + v->dump());
    out.push_back(e.get<std::string>());
  }
  return out;
}

template <size_t N>
std::array<double, N> vector(const json& v, const char* field, const Where& at) {
  if (!v.is_array() || v.size() != N) at.fail(field, "expected " + std::to_string(N) + " numbers, got " + v.dump());
  std::array<double, N> out{};
  for (size_t i = 0; i < N; ++i) {
    if (!v[i].is_number()) at.fail(field, "expected " + std::to_string(N) + " numbers, got " + v.dump());
    out[i] = v[i].get<double>();
  }
  return out;
}

TaskType taskType(const std::string& s, const Where& at) {
  for (TaskType t : {TaskType::kPosition, TaskType::kOrientation, TaskType::kPose, TaskType::kCom,
                     TaskType::kPosture, TaskType::kJointLimits, TaskType::kVelocity, TaskType::kExternal})
    if (s == toString(t)) return t;
  at.fail("type", "unknown task type '" + s +
                      "' (position, orientation, pose, com, posture, joint_limits, velocity, external)");
}

// Axis names -> indices 0-5 (x y z of the position, rx ry rz of the orientation).
std::vector<int> axes(const json& task, TaskType type, const Where& at) {
  std::vector<int> out;
  const bool has_lin = type != TaskType::kOrientation;
  const bool has_ang = type == TaskType::kOrientation || type == TaskType::kPose;
  for (const std::string& a : strings(task, "axes", at)) {
    int i = -1;
    if (has_lin && (a == "x" || a == "y" || a == "z")) i = a[0] - 'x';
    if (has_ang && (a == "rx" || a == "ry" || a == "rz")) i = 3 + (a[1] - 'x');
    if (i < 0) at.fail("axes", "unknown axis '" + a + "' for a " + toString(type) + " task");
    for (int j : out)
      if (j == i) at.fail("axes", "axis '" + a + "' given twice");
    out.push_back(i);
  }
  if (out.empty()) {  // all axes of the task
    if (has_lin) out = {0, 1, 2};
    if (has_ang) for (int i = 3; i < 6; ++i) out.push_back(i);
  }
  return out;
}

void frameTarget(const json& task, TaskConfig& t, const Where& at) {
  const json* v = find(task, "target");
  if (v == nullptr || (v->is_string() && v->get<std::string>() == "initial")) return;
  t.target_initial = false;
  if (t.type == TaskType::kPosition) {
    t.target_position = vector<3>(*v, "target", at);
    return;
  }
  if (!v->is_object()) at.fail("target", "expected \"initial\" or {\"position\": [x,y,z], \"quaternion\": [x,y,z,w]}");
  if (t.type == TaskType::kPose) {
    const json* p = find(*v, "position");
    if (p == nullptr) at.fail("target.position", "missing");
    t.target_position = vector<3>(*p, "target.position", at);
  }
  const json* q = find(*v, "quaternion");
  if (q == nullptr) at.fail("target.quaternion", "missing");
  t.target_quaternion = vector<4>(*q, "target.quaternion", at);
  const auto& e = t.target_quaternion;
  const double n = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]);
  if (n < 1e-9) at.fail("target.quaternion", "zero quaternion");
  for (double& c : t.target_quaternion) c /= n;
}

TaskConfig parseTask(const json& task, size_t index, Where at, const StackConfig& stack) {
  if (!task.is_object()) at.fail("tasks[" + std::to_string(index) + "]", "expected an object");
  TaskConfig t;
  t.name = text(task, "name", at);
  at.task = t.name;
  t.type = taskType(text(task, "type", at), at);
  t.gain = number(task, "gain", 1.0, at);
  t.weight = number(task, "weight", 1.0, at);
  if (t.gain < 0) at.fail("gain", "must be >= 0");
  if (t.weight <= 0) at.fail("weight", "must be > 0");
  static const std::map<TaskType, std::set<std::string>> allowed = {
      {TaskType::kPosition, {"frame", "axes", "target"}},
      {TaskType::kOrientation, {"frame", "axes", "target"}},
      {TaskType::kPose, {"frame", "axes", "target"}},
      {TaskType::kCom, {"axes", "target"}},
      {TaskType::kPosture, {"reference", "joints"}},
      {TaskType::kJointLimits, {"k", "dt", "velocity_limits"}},
      {TaskType::kVelocity, {"joints", "include_base"}},
      {TaskType::kExternal, {"id", "required", "deadline_ms", "max_rows"}},
  };
  for (auto it = task.begin(); it != task.end(); ++it) {  // a typo must not pass silently
    const std::string& key = it.key();
    if (key == "name" || key == "type" || key == "gain" || key == "weight" || key == "comment") continue;
    if (allowed.at(t.type).count(key) == 0) at.fail(key, std::string("not a field of a ") + toString(t.type) + " task");
  }
  switch (t.type) {
    case TaskType::kPosition:
    case TaskType::kOrientation:
    case TaskType::kPose:
      t.frame = text(task, "frame", at);
      t.axes = axes(task, t.type, at);
      frameTarget(task, t, at);
      break;
    case TaskType::kCom: {
      t.axes = axes(task, t.type, at);
      const json* v = find(task, "target");
      if (v != nullptr && !(v->is_string() && v->get<std::string>() == "initial")) {
        t.target_initial = false;
        t.target_position = vector<3>(*v, "target", at);
      }
      break;
    }
    case TaskType::kPosture: {
      t.joints = strings(task, "joints", at);
      const json* r = find(task, "reference");
      if (r == nullptr || (r->is_string() && r->get<std::string>() == "initial")) break;
      t.target_initial = false;
      if (r->is_string()) {
        t.reference_state = r->get<std::string>();
        if (stack.srdf.empty()) at.fail("reference", "group state '" + t.reference_state + "' needs robot.srdf");
      } else if (r->is_object()) {
        for (auto it = r->begin(); it != r->end(); ++it) {
          if (!it->is_number()) at.fail("reference." + it.key(), "expected a number, got " + it->dump());
          t.reference_values.emplace_back(it.key(), it->get<double>());
        }
      } else {
        at.fail("reference", "expected \"initial\", an SRDF group state name or {joint: value}");
      }
      break;
    }
    case TaskType::kJointLimits:
      t.k = number(task, "k", 0.5, at);
      t.dt = number(task, "dt", stack.control_period, at);
      t.velocity_limits = boolean(task, "velocity_limits", true, at);
      if (!(t.k > 0 && t.k <= 1)) at.fail("k", "must be in (0, 1]");
      if (!(t.dt > 0)) at.fail("dt", "must be > 0");
      break;
    case TaskType::kVelocity:
      t.joints = strings(task, "joints", at);
      t.include_base = boolean(task, "include_base", t.joints.empty(), at);
      break;
    case TaskType::kExternal:
      t.block_id = text(task, "id", at, t.name.c_str());
      t.required = boolean(task, "required", false, at);
      t.deadline_s = seconds(task, "deadline_ms", stack.timing.block_deadline_s * 1e3, cli::above(0, 1e9), at,
                             "deadline_ms");
      // The controller sizes the solver for it when the stack is built, and the solver's
      // workspace grows with the square of the rows.
      t.max_rows = whole(task, "max_rows", 64, 0, kMaxExternalRows, at);
      break;
  }
  return t;
}

std::string resolve(const std::string& path, const std::string& origin) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(origin).parent_path() / path).lexically_normal().string();
}

}  // namespace

StackConfig parseStackConfig(const std::string& json_text, const std::string& origin) {
  Where at{origin, "", ""};
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range.406: a number overflow (1e999)
    at.fail("", std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) at.fail("", "expected a JSON object");
  onlyKeys(root, "", {"robot", "control_period", "solver", "timing", "unlisted_blocks", "levels"}, at);
  StackConfig cfg;
  cfg.file = origin;

  const json* robot = find(root, "robot");
  if (robot == nullptr || !robot->is_object()) at.fail("robot", "missing (an object with urdf, srdf, free_flyer)");
  onlyKeys(*robot, "robot", {"urdf", "srdf", "free_flyer"}, at);
  cfg.urdf = resolve(text(*robot, "urdf", at), origin);
  cfg.srdf = resolve(text(*robot, "srdf", at, ""), origin);
  cfg.free_flyer = boolean(*robot, "free_flyer", true, at);

  cfg.control_period = number(root, "control_period", 0.001, at);
  if (!(cfg.control_period > 0)) at.fail("control_period", "must be > 0");

  // The loop publishes no multipliers: computing them (Result::lambda) is opt-in.
  cfg.solver.compute_multipliers = false;
  if (const json* s = find(root, "solver")) {
    onlyKeys(*s, "solver", {"compute_multipliers", "time_warm_start", "damping", "max_iterations"}, at);
    cfg.solver.compute_multipliers = boolean(*s, "compute_multipliers", false, at);
    cfg.solver.time_warm_start = boolean(*s, "time_warm_start", true, at);
    cfg.solver.damping = number(*s, "damping", 0.0, at);
    cfg.solver.max_iterations = whole(*s, "max_iterations", 0, 0, 1000000000, at);
    // The solver's own check (a negative damping was taken as none), with the file named.
    if (auto why = checkOptions(cfg.solver)) at.fail("solver", *why);
  }
  if (const json* t = find(root, "timing")) {
    onlyKeys(*t, "timing", {"mode", "sync_timeout_ms", "block_deadline_ms", "state_deadline_ms"}, at);
    const std::string mode = text(*t, "mode", at, "latest");
    if (mode == "latest") cfg.timing.mode = TimingMode::kLatest;
    else if (mode == "synchronous") cfg.timing.mode = TimingMode::kSynchronous;
    else at.fail("timing.mode", "expected \"latest\" or \"synchronous\", got '" + mode + "'");
    cfg.timing.sync_timeout_s = seconds(*t, "sync_timeout_ms", 50, cli::within(0, 1e9), at, "timing.sync_timeout_ms");
    cfg.timing.block_deadline_s =
        seconds(*t, "block_deadline_ms", 20, cli::above(0, 1e9), at, "timing.block_deadline_ms");
    cfg.timing.state_deadline_s =
        seconds(*t, "state_deadline_ms", 100, cli::above(0, 1e9), at, "timing.state_deadline_ms");
  }
  const std::string unlisted = text(root, "unlisted_blocks", at, "reject");
  if (unlisted == "reject") cfg.unlisted = UnlistedBlocks::kReject;
  else if (unlisted == "as_published") cfg.unlisted = UnlistedBlocks::kAsPublished;
  else at.fail("unlisted_blocks", "expected \"reject\" or \"as_published\", got '" + unlisted + "'");

  const json* levels = find(root, "levels");
  if (levels == nullptr || !levels->is_array() || levels->empty()) at.fail("levels", "missing or empty");
  std::set<std::string> task_names, level_names, block_ids;
  for (size_t k = 0; k < levels->size(); ++k) {
    const json& l = (*levels)[k];
    Where lat = at;
    if (!l.is_object()) lat.fail("levels[" + std::to_string(k) + "]", "expected an object");
    LevelConfig level;
    level.name = text(l, "name", lat);
    lat.level = level.name;
    if (!level_names.insert(level.name).second) lat.fail("name", "two levels have this name");
    const json* tasks = find(l, "tasks");
    if (tasks == nullptr || !tasks->is_array() || tasks->empty()) lat.fail("tasks", "missing or empty");
    for (size_t i = 0; i < tasks->size(); ++i) {
      TaskConfig t = parseTask((*tasks)[i], i, lat, cfg);
      Where tat = lat;
      tat.task = t.name;
      if (!task_names.insert(t.name).second) tat.fail("name", "two tasks have this name");
      if (t.type == TaskType::kExternal && !block_ids.insert(t.block_id).second)
        tat.fail("id", "block '" + t.block_id + "' is placed twice in the stack");
      level.tasks.push_back(std::move(t));
    }
    cfg.levels.push_back(std::move(level));
  }
  return cfg;
}

StackConfig loadStackConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the stack file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseStackConfig(ss.str(), path);
}

}  // namespace hqp::controller
