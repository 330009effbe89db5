// Task factory: checks the names of the config against the model, so that a typo in a frame
// or joint name is reported with its place in the stack file, not as a bare out_of_range.
#include <sstream>

#include "com_task.hpp"
#include "frame_task.hpp"
#include "joint_tasks.hpp"

namespace hqp::controller {

namespace {

struct Place {
  const std::string& file;
  const std::string& level;
  const std::string& task;
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw ConfigError(file + ": level '" + level + "' task '" + task + "' field '" + field + "': " + what);
  }
};

int joint1(const geometry::Model& model, const std::string& name, const Place& at, const std::string& field) {
  auto it = model.joint_index.find(name);
  if (it == model.joint_index.end()) at.fail(field, "unknown joint '" + name + "' in " + model.urdf_path);
  if (model.joints[static_cast<size_t>(it->second)].type == geometry::JointType::kFreeFlyer)
    at.fail(field, "'" + name + "' is the free-flyer, not a 1-dof joint");
  return it->second;
}

// The selected 1-dof joints (all when names is empty).
std::vector<JointRef> selectJoints(const geometry::Model& model, const std::vector<std::string>& names,
                                   const Place& at) {
  std::vector<JointRef> out;
  if (names.empty()) {
    for (size_t i = 0; i < model.joints.size(); ++i) {
      const geometry::Joint& j = model.joints[i];
      if (j.type != geometry::JointType::kFreeFlyer) out.push_back({static_cast<int>(i), j.idx_q, j.idx_v});
    }
    return out;
  }
  for (const std::string& n : names) {
    const int i = joint1(model, n, at, "joints");
    const geometry::Joint& j = model.joints[static_cast<size_t>(i)];
    out.push_back({i, j.idx_q, j.idx_v});
  }
  return out;
}

}  // namespace

std::unique_ptr<Task> makeTask(const TaskConfig& c, const geometry::Model& model, const geometry::Srdf* srdf,
                               const std::string& file, const std::string& level) {
  const Place at{file, level, c.name};
  switch (c.type) {
    case TaskType::kPosition:
    case TaskType::kOrientation:
    case TaskType::kPose: {
      auto it = model.frame_index.find(c.frame);
      if (it == model.frame_index.end()) at.fail("frame", "unknown frame '" + c.frame + "' in " + model.urdf_path);
      return std::make_unique<FrameTask>(c, it->second, model.nv);
    }
    case TaskType::kCom:
      // A robot without mass has no centre of mass: the rows would be zero (the task silently
      // a conflict of its level, its error never reduced).
      if (!(model.total_mass > 0.0)) at.fail("type", "a com task needs a robot with mass; " + model.urdf_path + " has none");
      return std::make_unique<ComTask>(c);
    case TaskType::kPosture: {
      std::vector<JointRef> joints = selectJoints(model, c.joints, at);
      Eigen::VectorXd reference = model.neutralConfiguration();
      if (!c.reference_state.empty()) {
        try {
          reference = geometry::groupStateConfiguration(model, *srdf, c.reference_state);
        } catch (const std::exception& e) {
          at.fail("reference", std::string("group state '") + c.reference_state + "': " + e.what());
        }
      }
      std::vector<std::pair<int, double>> overrides;
      for (const auto& [name, value] : c.reference_values) {
        const int i = joint1(model, name, at, "reference." + name);
        overrides.emplace_back(model.joints[static_cast<size_t>(i)].idx_q, value);
      }
      return std::make_unique<PostureTask>(c, model, std::move(joints), std::move(reference), std::move(overrides));
    }
    case TaskType::kVelocity: {
      std::vector<int> columns;
      std::vector<std::string> labels;
      if (c.include_base && model.free_flyer) {
        static const char* base[6] = {"base.vx", "base.vy", "base.vz", "base.wx", "base.wy", "base.wz"};
        for (int i = 0; i < 6; ++i) {
          columns.push_back(model.joints[0].idx_v + i);
          labels.emplace_back(base[i]);
        }
      }
      for (const JointRef& j : selectJoints(model, c.joints, at)) {
        columns.push_back(j.idx_v);
        labels.push_back(model.joints[static_cast<size_t>(j.joint)].name);
      }
      return std::make_unique<VelocityTask>(c, std::move(columns), std::move(labels));
    }
    case TaskType::kJointLimits:
      return std::make_unique<JointLimitTask>(c, model);
    case TaskType::kExternal:
      break;
  }
  at.fail("type", "external blocks are not built-in tasks");
}

}  // namespace hqp::controller
