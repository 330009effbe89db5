// hqp-run-summary: summary of an hqp-record JSONL recording of the TALOS graph (or any robot):
// at every recorded robot_state, the joint-limit violation, the smallest collision distance and
// the hand error to the hand target published last before the state's stamp; the drift of the
// feet and the CoM from the first state; solver statistics from solver_diagnostics.
// Usage: hqp-run-summary --help.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hqp_cli/parse.hpp"
#include "hqp_cli/quantile.hpp"
#include "run_check.hpp"

namespace {

using Json = nlohmann::json;

const char* kUsage =
    "usage: hqp-run-summary --recording FILE --urdf F [--srdf F] [--obstacles F] [--free-flyer]\n"
    "                       [--hand-frame F] [--hand-task T] [--feet F1,F2] [--d-s M] [--json FILE]\n"
    "Reads a JSONL file of hqp-record (robot_state, solver_diagnostics, task_targets) and prints:\n"
    "hand error to the target of --hand-task (default right_hand, frame gripper_right_base_link)\n"
    "at the end of each target, max joint-limit violation, min collision distance (pairs within\n"
    "5 cm; SRDF-filtered self pairs and obstacles) against --d-s (default 0.005 m), drift of the\n"
    "--feet frames (default left_sole_link,right_sole_link) and of the CoM, solver statistics.\n"
    "--json writes the figures as one JSON object. Exit 0, 1 on unreadable input, 2 on bad flags.\n";

using hqp::cli::quantile;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

/// A sample's header.stamp [s]; 0 when it has none.
double stampOf(const Json& d) {
  if (!d.is_object() || !d.contains("header") || !d["header"].is_object() || !d["header"].contains("stamp")) return 0;
  const Json& st = d["header"]["stamp"];
  if (!st.is_object()) return 0;
  return st.value("sec", 0.0) + 1e-9 * st.value("nanosec", 0.0);
}

hqp::runcheck::StateSample sampleOf(const Json& d) {
  hqp::runcheck::StateSample s;
  s.seq = d.at("seq").get<std::uint64_t>();
  s.stamp = d.at("header").at("stamp").at("sec").get<double>() +
            1e-9 * d.at("header").at("stamp").at("nanosec").get<double>();
  s.names = d.at("name").get<std::vector<std::string>>();
  s.position = d.at("position").get<std::vector<double>>();
  s.has_free_flyer = d.at("has_free_flyer").get<bool>();
  if (s.has_free_flyer) {
    const Json& p = d.at("base_pose");
    s.base = {p["position"]["x"].get<double>(),    p["position"]["y"].get<double>(),
              p["position"]["z"].get<double>(),    p["orientation"]["x"].get<double>(),
              p["orientation"]["y"].get<double>(), p["orientation"]["z"].get<double>(),
              p["orientation"]["w"].get<double>()};
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string recording, urdf, srdf, obstacles, json_out;
  std::string hand_frame = "gripper_right_base_link", hand_task = "right_hand";
  std::vector<std::string> feet = {"left_sole_link", "right_sole_link"};
  bool free_flyer = false;
  double d_s = 0.005;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--help" || a == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (a == "--recording") recording = value();
      else if (a == "--urdf") urdf = value();
      else if (a == "--srdf") srdf = value();
      else if (a == "--obstacles") obstacles = value();
      else if (a == "--free-flyer") free_flyer = true;
      else if (a == "--hand-frame") hand_frame = value();
      else if (a == "--hand-task") hand_task = value();
      else if (a == "--feet") feet = split(value());
      else if (a == "--d-s") d_s = hqp::cli::number_arg(a, value());
      else if (a == "--json") json_out = value();
      else throw std::invalid_argument("unknown argument " + a);
    }
    if (recording.empty() || urdf.empty()) throw std::invalid_argument("--recording and --urdf are required");
  } catch (const std::exception& e) {
    std::cerr << "hqp-run-summary: " << e.what() << "\n" << kUsage;
    return 2;
  }

  try {
    hqp::runcheck::StateChecker checker(urdf, srdf, obstacles, free_flyer);
    std::ifstream in(recording);
    if (!in) throw std::runtime_error("cannot read " + recording);

    // The hand targets, in the order of their publication stamps. A state belongs to the target
    // published last before its own stamp: the recorder may receive a target seconds after the
    // solver did (a reliable sample repaired at the writer's next heartbeat, 3 s by default), and
    // in file order the states meanwhile, already on their way to the new target, counted as the
    // old one's end (a demo run read 0.23 m for a target the hand had reached to 1e-7).
    struct Segment {
      Eigen::Vector3d target;
      double stamp = 0;           // publication [s]
      double final_error = NAN;   // at the state with the latest stamp in it
      double last_state = -INFINITY;
      long states = 0;
    };
    std::vector<Segment> segments;
    {
      std::ifstream scan(recording);
      int scan_line = 0;
      for (std::string line; std::getline(scan, line);) {
        ++scan_line;
        if (line.find("task_targets") == std::string::npos) continue;  // most lines: no parse
        Json rec;
        try {
          rec = Json::parse(line);
        } catch (const std::exception&) {
          continue;  // a line cut by a kill: the main pass counts it
        }
        try {
          if (!rec.is_object() || rec.value("topic", "") != "task_targets") continue;
          const Json& d = rec.at("data");
          if (d.value("task", "") != hand_task) continue;
          const Json& p = d.at("pose").at("position");
          double stamp = stampOf(d);
          if (!(stamp > 0)) stamp = rec.value("t", 0.0);  // a sample without a stamp: its reception
          segments.push_back(
              {Eigen::Vector3d(p.at("x").get<double>(), p.at("y").get<double>(), p.at("z").get<double>()), stamp});
        } catch (const std::exception& e) {
          throw std::runtime_error(recording + ": line " + std::to_string(scan_line) + ": " + e.what());
        }
      }
      std::stable_sort(segments.begin(), segments.end(),
                       [](const Segment& a, const Segment& b) { return a.stamp < b.stamp; });
    }
    constexpr double kBelowTolerance = 1e-9;  // [m]
    long states = 0, below_ds = 0, bad_lines = 0;
    double max_violation = 0, min_distance = INFINITY;
    std::map<int, double> preexisting;
    std::string preexisting_names;
    double preexisting_decrease = 0;
    std::string worst_joint, closest_pair;
    std::vector<Eigen::Isometry3d> feet0;
    Eigen::Vector3d com0 = Eigen::Vector3d::Zero();
    double feet_drift = 0, feet_rot_drift = 0, com_drift = 0;
    double hand_error = NAN;
    std::vector<double> solve, cycle, iters;
    long diags = 0, holds = 0, not_optimal = 0, rejected = 0;
    Json last_diag;

    int line_number = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_number;
      if (line.empty()) continue;
      Json rec;
      try {
        rec = Json::parse(line);
      } catch (const std::exception&) {
        ++bad_lines;  // a line cut by a kill: ignore
        continue;
      }
      // A record that parses but lacks a field (another tool's file, an older format) escaped
      // as the JSON library's message, without the file or line; likewise a wrong state.
      try {
        const std::string topic = rec.value("topic", "");
        const Json& d = rec["data"];
        if (topic == "robot_state") {
          const Eigen::VectorXd q = checker.configuration(sampleOf(d));
          const hqp::runcheck::StateMetrics m = checker.check(q);
          ++states;
          if (m.limit_violation > max_violation) {
            max_violation = m.limit_violation;
            worst_joint = m.worst_joint;
          }
          // Pairs closer than d_s at the first state are reported apart (e.g. two collision
          // bodies of one rigid part that the SRDF leaves enabled: their distance cannot change).
          if (states == 1)
            for (const auto& [pair, d] : m.close)
              if (d < d_s) {
                preexisting[pair] = d;
                preexisting_names += (preexisting_names.empty() ? "" : ", ") + checker.pairName(pair);
              }
          bool below = false;
          for (const auto& [pair, d] : m.close) {
            auto it = preexisting.find(pair);
            if (it != preexisting.end()) {
              preexisting_decrease = std::max(preexisting_decrease, it->second - d);
              continue;
            }
            if (d < min_distance) {
              min_distance = d;
              closest_pair = checker.pairName(pair);
            }
            // Held at d_s, the distance sits at d_s to rounding (1e-15 m below): not a violation.
            below = below || d < d_s - kBelowTolerance;
          }
          if (below) ++below_ds;
          if (feet0.empty()) {
            for (const auto& f : feet) feet0.push_back(checker.framePose(f));
            com0 = checker.com();
          }
          for (size_t k = 0; k < feet.size(); ++k) {
            const Eigen::Isometry3d X = checker.framePose(feet[k]);
            feet_drift = std::max(feet_drift, (X.translation() - feet0[k].translation()).norm());
            feet_rot_drift = std::max(feet_rot_drift, hqp::runcheck::rotationAngle(feet0[k].linear(), X.linear()));
          }
          com_drift = std::max(com_drift, (checker.com() - com0).norm());
          const double stamp = stampOf(d);
          const auto after = std::upper_bound(segments.begin(), segments.end(), stamp,
                                              [](double t, const Segment& s) { return t < s.stamp; });
          if (after != segments.begin()) {
            Segment& seg = *(after - 1);
            const double error = (checker.framePose(hand_frame).translation() - seg.target).norm();
            if (stamp >= seg.last_state) {
              seg.last_state = stamp;
              seg.final_error = error;
            }
            ++seg.states;
            if (after == segments.end()) hand_error = error;  // the last target's
          }
        } else if (topic == "solver_diagnostics") {
          ++diags;
          solve.push_back(d["solve_time"].get<double>() * 1e6);
          cycle.push_back(d["cycle_time"].get<double>() * 1e6);
          iters.push_back(d["iterations"].get<double>());
          if (d["status"].get<int>() != 0) ++not_optimal;
          if (d["status_text"].get<std::string>().find("hold") != std::string::npos) ++holds;
          if (!d["rejected_blocks"].empty()) ++rejected;
          last_diag = d;
        }
      } catch (const std::exception& e) {  // also a state of another robot (the checker's message)
        throw std::runtime_error(recording + ": line " + std::to_string(line_number) + ": " + e.what());
      }
    }
    if (states == 0) throw std::runtime_error(recording + ": no robot_state sample");

    std::printf("summary of %s\n", recording.c_str());
    std::printf("  robot states checked        %ld\n", states);
    for (size_t k = 0; k < segments.size(); ++k)
      std::printf("  target %zu [%.3f %.3f %.3f]  hand error at its end %.2e m (%ld states)\n", k + 1,
                  segments[k].target.x(), segments[k].target.y(), segments[k].target.z(), segments[k].final_error,
                  segments[k].states);
    std::printf("  final hand error            %.2e m (%s)\n", hand_error, hand_frame.c_str());
    std::printf("  max joint-limit violation   %.2e%s%s\n", max_violation, worst_joint.empty() ? "" : " at ",
                worst_joint.c_str());
    if (std::isfinite(min_distance))
      std::printf("  min collision distance      %.4f m (%s; d_s %.4f m; %ld states below d_s - 1e-9 m)\n", min_distance,
                  closest_pair.c_str(), d_s, below_ds);
    else
      std::printf("  min collision distance      > 0.05 m (no pair within 5 cm)\n");
    if (!preexisting.empty())
      std::printf("  below d_s from the start    %s (distance decreased by %.1e m at most)\n",
                  preexisting_names.c_str(), preexisting_decrease);
    std::printf("  feet drift                  %.2e m, %.2e rad; CoM drift %.2e m\n", feet_drift, feet_rot_drift,
                com_drift);
    std::printf("  solver cycles               %ld (%ld not optimal, %ld hold, %ld with a rejected block)\n", diags,
                not_optimal, holds, rejected);
    if (diags > 0) {
      std::printf("  solve time [us]             median %.0f  p99 %.0f  max %.0f\n", quantile(solve, 0.5),
                  quantile(solve, 0.99), quantile(solve, 1.0));
      std::printf("  cycle time [us]             median %.0f  p99 %.0f  max %.0f\n", quantile(cycle, 0.5),
                  quantile(cycle, 0.99), quantile(cycle, 1.0));
      std::printf("  iterations                  median %.0f  max %.0f\n", quantile(iters, 0.5), quantile(iters, 1.0));
      std::printf("  levels (rows):");
      for (size_t k = 0; k < last_diag["level_names"].size(); ++k)
        std::printf(" %s(%d)", last_diag["level_names"][k].get<std::string>().c_str(),
                    last_diag["level_rows"][k].get<int>());
      std::printf("\n");
    }
    if (bad_lines > 0) std::printf("  (%ld unreadable line(s) skipped)\n", bad_lines);
    if (!json_out.empty()) {
      Json o{{"states", states},          {"final_hand_error", hand_error},     {"max_limit_violation", max_violation},
             {"min_distance", std::isfinite(min_distance) ? Json(min_distance) : Json(nullptr)},
             {"states_below_ds", below_ds}, {"feet_drift", feet_drift},       {"feet_rot_drift", feet_rot_drift},
             {"com_drift", com_drift},    {"cycles", diags},                  {"holds", holds},
             {"not_optimal", not_optimal}, {"solve_us_median", quantile(solve, 0.5)},
             {"solve_us_p99", quantile(solve, 0.99)}};
      std::ofstream(json_out) << o.dump() << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "hqp-run-summary: " << e.what() << "\n";
    return 1;
  }
}
