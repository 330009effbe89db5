// Stack file parsing and model checks: errors name the file, level, task and field.
#include <gtest/gtest.h>

#include <fstream>

#include "hqp_controller/controller.hpp"
#include "talos_fixture.hpp"

namespace {

using hqp::controller::ConfigError;
using hqp::controller::Controller;
using hqp::controller::parseStackConfig;
using hqp::test::talosConfig;

// The message of the ConfigError thrown by f (fails the test when none is thrown).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

TEST(StackConfig, ParsesTheTalosStackFile) {
  const auto cfg = hqp::controller::loadStackConfig(HQP_TALOS_STACK_FILE);
  ASSERT_EQ(cfg.levels.size(), 6u);
  EXPECT_EQ(cfg.levels[0].tasks[0].type, hqp::controller::TaskType::kJointLimits);
  EXPECT_EQ(cfg.levels[1].tasks.size(), 2u);
  EXPECT_EQ(cfg.levels[3].tasks[0].type, hqp::controller::TaskType::kExternal);
  EXPECT_TRUE(cfg.levels[3].tasks[0].required);
  EXPECT_EQ(cfg.levelIndex("right_hand"), 4);
  Controller c(cfg);  // every frame and joint exists in the model
  EXPECT_EQ(c.nv(), 38);
  ASSERT_EQ(c.externals().size(), 1u);
  EXPECT_EQ(c.externals()[0].level, 3);
}

TEST(StackConfig, MissingFieldNamesFileLevelTaskField) {
  const std::string e = errorOf([] {
    talosConfig(R"([{"name": "reach", "tasks": [{"name": "hand", "type": "position", "gain": 1}]}])");
  });
  EXPECT_NE(e.find("test_stack.json"), std::string::npos) << e;
  EXPECT_NE(e.find("level 'reach'"), std::string::npos) << e;
  EXPECT_NE(e.find("task 'hand'"), std::string::npos) << e;
  EXPECT_NE(e.find("field 'frame'"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
}

TEST(StackConfig, UnknownFrameNamesTheFrame) {
  const auto cfg = talosConfig(R"([{"name": "reach", "tasks": [{"name": "hand", "type": "position", "frame": "no_such_link"}]}])");
  const std::string e = errorOf([&] { Controller c(cfg); });
  EXPECT_NE(e.find("level 'reach' task 'hand' field 'frame'"), std::string::npos) << e;
  EXPECT_NE(e.find("no_such_link"), std::string::npos) << e;
}

// A CoM task on a robot without mass: its rows were zero (a silent conflict of its level).
TEST(StackConfig, ComTaskNeedsARobotWithMass) {
  const std::string urdf = ::testing::TempDir() + "/massless.urdf";
  std::ofstream(urdf) << "<robot name='m'><link name='a'/><link name='b'/><joint name='j1' type='revolute'>"
                         "<parent link='a'/><child link='b'/><axis xyz='0 0 1'/>"
                         "<limit lower='-1' upper='1' velocity='1' effort='1'/></joint></robot>";
  auto cfg = talosConfig(R"([{"name": "balance", "tasks": [{"name": "com", "type": "com"}]}])");
  cfg.urdf = urdf;
  cfg.srdf.clear();
  cfg.free_flyer = false;
  const std::string e = errorOf([&] { Controller c(cfg); });
  EXPECT_NE(e.find("level 'balance' task 'com' field 'type': a com task needs a robot with mass; " + urdf + " has none"),
            std::string::npos)
      << e;
}

TEST(StackConfig, UnknownJointNamesTheJoint) {
  const auto cfg = talosConfig(
      R"([{"name": "rest", "tasks": [{"name": "post", "type": "posture", "joints": ["arm_left_1_joint", "elbow_99"]}]}])");
  const std::string e = errorOf([&] { Controller c(cfg); });
  EXPECT_NE(e.find("level 'rest' task 'post' field 'joints'"), std::string::npos) << e;
  EXPECT_NE(e.find("elbow_99"), std::string::npos) << e;
}

TEST(StackConfig, OtherErrors) {
  // unknown type, unknown field (typo), bad axis, duplicate names, no levels, bad JSON
  EXPECT_NE(errorOf([] { talosConfig(R"([{"name": "a", "tasks": [{"name": "t", "type": "teleport"}]}])"); })
                .find("field 'type': unknown task type 'teleport'"), std::string::npos);
  EXPECT_NE(errorOf([] { talosConfig(R"([{"name": "a", "tasks": [{"name": "t", "type": "com", "gian": 1}]}])"); })
                .find("field 'gian': not a field of a com task"), std::string::npos);
  EXPECT_NE(errorOf([] { talosConfig(R"([{"name": "a", "tasks": [{"name": "t", "type": "com", "axes": ["rx"]}]}])"); })
                .find("unknown axis 'rx'"), std::string::npos);
  EXPECT_NE(errorOf([] {
              talosConfig(R"([{"name": "a", "tasks": [{"name": "t", "type": "com"}]},
                              {"name": "b", "tasks": [{"name": "t", "type": "com"}]}])");
            }).find("level 'b' task 't' field 'name': two tasks"), std::string::npos);
  EXPECT_NE(errorOf([] { talosConfig("[]"); }).find("field 'levels'"), std::string::npos);
  EXPECT_NE(errorOf([] { parseStackConfig("{", "broken.json"); }).find("broken.json: not valid JSON"),
            std::string::npos);
  // A number beyond a double: the JSON library's out_of_range, not a parse_error (found by
  // tests/fuzz/run_fuzz.sh --target stack; it escaped without the file's name).
  EXPECT_NE(errorOf([] { parseStackConfig(R"({"comment": 1e999})", "huge.json"); })
                .find("huge.json: not valid JSON: [json.exception.out_of_range.406] number overflow"),
            std::string::npos);
  EXPECT_NE(errorOf([] { talosConfig(R"([{"name": "a", "tasks": [{"name": "t", "type": "joint_limits", "k": 2}]}])"); })
                .find("field 'k': must be in (0, 1]"), std::string::npos);
  EXPECT_NE(errorOf([] { talosConfig(R"([{"name": "a", "tasks": [{"name": "c", "type": "external"}]}])", R"("timing": {"mode": "fast"},)"); })
                .find("field 'timing.mode'"), std::string::npos);
  EXPECT_NE(errorOf([] { talosConfig(R"([{"name": "a", "tasks": [{"name": "c", "type": "external", "max_rows": 1000000}]}])"); })
                .find("task 'c' field 'max_rows': must be a whole number in [0, 20000], got 1e6"), std::string::npos);
  // Counts read as ints: 2.5 was truncated to 2, 1e30 was undefined (both now refused).
  EXPECT_NE(errorOf([] { talosConfig(R"([{"name": "a", "tasks": [{"name": "c", "type": "external", "max_rows": 2.5}]}])"); })
                .find("task 'c' field 'max_rows': must be a whole number in [0, 20000], got 2.5"), std::string::npos);
  EXPECT_NE(errorOf([] { talosConfig(R"([{"name": "a", "tasks": [{"name": "c", "type": "external", "deadline_ms": 1e300}]}])"); })
                .find("task 'c' field 'deadline_ms': must be in (0, 1e9]"), std::string::npos);
}

TEST(StackConfig, SolverOptionsAndTyposInTheFileObjects) {
  const std::string levels = R"([{"name": "a", "tasks": [{"name": "c", "type": "com"}]}])";
  // The loop publishes no multipliers: off unless asked for.
  EXPECT_FALSE(talosConfig(levels).solver.compute_multipliers);
  EXPECT_FALSE(talosConfig(levels, R"("solver": {"time_warm_start": true},)").solver.compute_multipliers);
  const auto on = talosConfig(levels, R"("solver": {"compute_multipliers": true, "damping": 0.01},)");
  EXPECT_TRUE(on.solver.compute_multipliers);
  EXPECT_DOUBLE_EQ(on.solver.damping, 0.01);
  // Solver options the solver cannot use, refused with the file named (a negative damping was
  // taken as none, a negative or fractional cap as the default or truncated).
  EXPECT_NE(errorOf([&] { talosConfig(levels, R"("solver": {"damping": -0.1},)"); })
                .find("field 'solver': SolverOptions::damping must be finite and >= 0, got -0.1"), std::string::npos);
  EXPECT_NE(errorOf([&] { talosConfig(levels, R"("solver": {"max_iterations": -1},)"); })
                .find("field 'max_iterations': must be a whole number in [0, 1e9], got -1"), std::string::npos);
  EXPECT_NE(errorOf([&] { talosConfig(levels, R"("solver": {"max_iterations": 1e30},)"); })
                .find("field 'max_iterations': must be a whole number"), std::string::npos);
  // A misspelt key of the solver, timing or top-level object is refused with its name.
  EXPECT_NE(errorOf([&] { talosConfig(levels, R"("solver": {"compute_multiplier": true},)"); })
                .find("field 'solver.compute_multiplier': not a field of the stack file's solver"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { talosConfig(levels, R"("timing": {"sync_timeout_ms": -5},)"); })
                .find("field 'timing.sync_timeout_ms': must be in [0, 1e9]"), std::string::npos);
  EXPECT_NE(errorOf([&] { talosConfig(levels, R"("timing": {"state_deadline_ms": 0},)"); })
                .find("field 'timing.state_deadline_ms': must be in (0, 1e9]"), std::string::npos);
  EXPECT_NE(errorOf([&] { talosConfig(levels, R"("timing": {"block_deadline": 20},)"); })
                .find("field 'timing.block_deadline'"), std::string::npos);
  // An object's place holding something else is refused by name (it once escaped as a JSON
  // library exception: "cannot use key() for non-object iterators", found by fuzzing --check).
  EXPECT_NE(errorOf([&] { talosConfig(levels, R"("solver": 5,)"); })
                .find("field 'solver': expected an object, got 5"), std::string::npos);
  EXPECT_NE(errorOf([&] { talosConfig(levels, R"("timing": [1],)"); })
                .find("field 'timing': expected an object, got [1]"), std::string::npos);
  EXPECT_NE(errorOf([&] { talosConfig(levels, R"("control_periode": 0.002,)"); })
                .find("field 'control_periode': not a field of the stack file's top level"),
            std::string::npos);
}

}  // namespace
