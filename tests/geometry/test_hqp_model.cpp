// The hqp-model command-line tool, run as a process: --help, the TALOS summary (893 enabled
// pairs), JSON output at half_sitting (frame placement equal to the library's FK, 6 x nv
// Jacobians), and errors that exit non-zero with a message naming the bad file or frame.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "hqp/geometry/kinematics.hpp"
#include "hqp/geometry/srdf.hpp"
#include "robots.hpp"

using namespace hqp::geometry;

namespace {

struct CliRun {
  int rc = -1;
  std::string out;  // stdout, plus stderr when merged
};

/// Runs hqp-model with `args` (shell syntax); stderr goes to stdout when merge_stderr.
CliRun runCli(const std::string& args, bool merge_stderr = false) {
  const std::string cmd = std::string("'") + HQP_MODEL_EXE + "' " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int status = pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const std::string kTalos = test::robotsDir() + "/talos/";
const std::string kTalosArgs =
    "--urdf '" + kTalos + "talos_reduced.urdf' --srdf '" + kTalos + "talos.srdf' --free-flyer";

}  // namespace

TEST(HqpModel, HelpExitsZero) {
  const CliRun r = runCli("--help");
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("usage: hqp-model"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--frames"), std::string::npos);
}

TEST(HqpModel, TalosSummaryListsEnabledPairs) {
  const CliRun text = runCli(kTalosArgs);
  ASSERT_EQ(text.rc, 0) << text.out;
  EXPECT_NE(text.out.find("pairs: 893 enabled of 1326"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("collision bodies (52)"), std::string::npos);
  const CliRun j = runCli(kTalosArgs + " --json");
  ASSERT_EQ(j.rc, 0);
  const nlohmann::json doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc.at("pairs_enabled").get<int>(), 893);
  EXPECT_EQ(doc.at("pairs_total").get<int>(), 1326);
  EXPECT_EQ(doc.at("enabled_pairs").size(), 893u);
  EXPECT_EQ(doc.at("collision_bodies").size(), 52u);
  EXPECT_EQ(doc.at("nv").get<int>(), 38);
}

TEST(HqpModel, JsonAtHalfSitting) {
  const CliRun r = runCli(kTalosArgs + " --json --q half_sitting --frames leg_left_6_link,arm_right_7_link");
  ASSERT_EQ(r.rc, 0) << r.out;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  // The same placement as the library computes.
  const Model m = loadModel(kTalos + "talos_reduced.urdf", {true});
  const Eigen::VectorXd q = groupStateConfiguration(m, loadSrdf(kTalos + "talos.srdf"), "half_sitting");
  Data d(m);
  forwardKinematics(m, d, q);
  ASSERT_EQ(doc.at("nv").get<int>(), m.nv);
  ASSERT_EQ(doc.at("q").size(), static_cast<size_t>(m.nq));
  for (const std::string name : {"leg_left_6_link", "arm_right_7_link"}) {
    const auto& f = doc.at("frames").at(name);
    const auto p = f.at("p_WF").get<std::vector<double>>();
    ASSERT_EQ(p.size(), 3u);
    const Eigen::Vector3d expected = d.X_WF[m.frameId(name)].translation();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], expected[i], 1e-9) << name;
    EXPECT_EQ(f.at("quat_WF_xyzw").size(), 4u);
    const auto& J = f.at("J_WF_world_aligned");
    ASSERT_EQ(J.size(), 6u) << name;
    for (const auto& row : J) EXPECT_EQ(row.size(), static_cast<size_t>(m.nv)) << name;
  }
  EXPECT_EQ(doc.at("com").at("J_WCom").size(), 3u);
  for (const auto& pair : doc.at("pairs")) EXPECT_EQ(pair.at("J_d").size(), static_cast<size_t>(m.nv));
}

TEST(HqpModel, ErrorsExitNonZeroNamingTheCulprit) {
  CliRun r = runCli("--urdf /nonexistent/robot.urdf", true);
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("/nonexistent/robot.urdf"), std::string::npos) << r.out;
  r = runCli("--urdf '" + test::dataDir() + "/malformed.urdf'", true);
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("malformed"), std::string::npos) << r.out;
  // (the small planar arm keeps these fast: each run loads the model and its collision hulls)
  const std::string planar = "--urdf '" + test::dataDir() + "/planar_2link.urdf'";
  r = runCli(planar + " --json --q neutral --frames tip,no_such_frame", true);
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("no_such_frame"), std::string::npos) << r.out;
  r = runCli(planar + " --srdf /nonexistent/talos.srdf", true);
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("/nonexistent/talos.srdf"), std::string::npos) << r.out;
  r = runCli(planar + " --q 0.1,0.2", true);  // nq is 3
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("nq = 3"), std::string::npos) << r.out;
  // Bad flag values: exit 2, the flag named.
  const std::pair<std::string, std::string> bad_values[] = {
      {" --q nan,0.2,0.3", "--q value 0: expected a number, got 'nan'"},  // values, not a group_state's name
      {" --q neutral --margin -0.1", "--margin: must be >= 0"},
      {" --hull-tolerance -2", "--hull-tolerance: must be >= 0"}};
  for (const auto& [args, says] : bad_values) {
    r = runCli(planar + args, true);
    EXPECT_EQ(r.rc, 2) << args;
    EXPECT_NE(r.out.find(says), std::string::npos) << r.out;
  }
  r = runCli(planar + " --obstacles '" + test::dataDir() + "/obstacles_bad_type.json'", true);
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("obstacles_bad_type.json"), std::string::npos) << r.out;
  r = runCli(kTalosArgs + " --q no_such_state", true);
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("no_such_state"), std::string::npos) << r.out;
  r = runCli("--bogus", true);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("--bogus"), std::string::npos) << r.out;
  r = runCli("", true);  // --urdf missing
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("--urdf"), std::string::npos) << r.out;
}
