#include "collision_config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "hqp_cli/parse.hpp"

namespace hqp::components {
namespace {

// std::to_string prints 6 decimals ("0.000000" for 1e-9); the shortest exact form is clearer.
std::string number(double x) { return cli::format_number(x); }

std::string relative_to(const std::string& file, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(file).parent_path() / path).lexically_normal().string();
}

}  // namespace

void set_level(CollisionConfig& cfg, const std::string& text) {
  if (text.empty()) throw std::invalid_argument("empty level");
  if (const std::optional<int> index = cli::parse_int(text)) {
    if (*index < 0) throw std::invalid_argument("level index must be >= 0: " + text);
    cfg.level = *index;
    cfg.level_name.clear();
  } else if (cli::parse_double(text)) {
    // A number that is no int index ("1.5", "4294967296") would otherwise be a level name
    // that no stack has.
    throw std::invalid_argument("level index must be a whole number in [0, 2147483647]: " + text);
  } else {
    cfg.level = -1;
    cfg.level_name = text;
  }
}

void set_damper_rows(CollisionConfig& cfg, const std::string& text) {
  if (text == "plane") cfg.plane_rows = true;
  else if (text == "witness") cfg.plane_rows = false;
  else throw std::invalid_argument("damper_rows must be \"plane\" or \"witness\" (got \"" + text + "\")");
}

void load_collision_config(const std::string& path, CollisionConfig& cfg) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read config " + path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  static const std::set<std::string> known = {"urdf", "srdf", "obstacles", "free_flyer", "block_id",
                                              "level", "d_i", "d_s", "xi", "d_inc", "damper_rows",
                                              "max_rows_per_pair", "deadline_ms",
                                              "lease_ms", "duration_s", "comment"};
  for (const auto& [key, value] : j.items()) {
    if (known.count(key) == 0) throw std::runtime_error(path + ": unknown key '" + key + "'");
  }
  try {
    if (j.contains("urdf")) cfg.urdf = relative_to(path, j["urdf"].get<std::string>());
    if (j.contains("srdf")) cfg.srdf = relative_to(path, j["srdf"].get<std::string>());
    if (j.contains("obstacles")) cfg.obstacles = relative_to(path, j["obstacles"].get<std::string>());
    cfg.free_flyer = j.value("free_flyer", cfg.free_flyer);
    cfg.block_id = j.value("block_id", cfg.block_id);
    if (j.contains("level")) {
      // Either an index (2) or the name of a level of the solver's stack ("collision").
      // (As a long long: get<int> wrapped 4294967296 to level 0; set_level checks the range.)
      set_level(cfg, j["level"].is_number_integer() ? std::to_string(j["level"].get<long long>())
                                                    : j["level"].get<std::string>());
    }
    cfg.damper.d_i = j.value("d_i", cfg.damper.d_i);
    cfg.damper.d_s = j.value("d_s", cfg.damper.d_s);
    cfg.damper.xi = j.value("xi", cfg.damper.xi);
    cfg.damper.d_inc = j.value("d_inc", cfg.damper.d_inc);
    if (j.contains("damper_rows")) set_damper_rows(cfg, j["damper_rows"].get<std::string>());
    if (j.contains("max_rows_per_pair")) {
      // As a number first: get<int> wrapped an integer beyond int (4294967297 became 1).
      const double rows = j["max_rows_per_pair"].get<double>();
      const std::string problem = cli::whole_problem(rows, 1, 1000);
      if (!problem.empty()) throw std::invalid_argument("max_rows_per_pair " + problem);
      cfg.plane.max_rows_per_pair = static_cast<int>(rows);
    }
    cfg.deadline_ms = j.value("deadline_ms", cfg.deadline_ms);
    cfg.lease_ms = j.value("lease_ms", cfg.lease_ms);
    cfg.duration_s = j.value("duration_s", cfg.duration_s);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

void check_collision_config(const CollisionConfig& cfg) {
  if (cfg.urdf.empty()) throw std::invalid_argument("no URDF (--urdf or \"urdf\" in --config)");
  if (cfg.block_id.empty()) throw std::invalid_argument("empty block id");
  if (cfg.level < 0 && cfg.level_name.empty()) throw std::invalid_argument("no level (--level)");
  const geometry::DamperParams& p = cfg.damper;
  // Key names as in the file (the flags are the same with dashes: --d-s, --d-i, --d-inc).
  if (!(std::isfinite(p.d_s) && p.d_s >= 0)) throw std::invalid_argument("d_s must be >= 0 (got " + number(p.d_s) + ")");
  if (!(std::isfinite(p.d_i) && p.d_s < p.d_i)) {
    throw std::invalid_argument("d_i must be > d_s (got d_i " + number(p.d_i) + ", d_s " + number(p.d_s) + ")");
  }
  // geometry treats a d_inc below d_i as d_i; here it is an error, a typo must not silently
  // drop the rows that cover the block lag.
  if (!(std::isfinite(p.d_inc) && p.d_inc >= p.d_i)) {
    throw std::invalid_argument("d_inc must be >= d_i (got d_inc " + number(p.d_inc) + ", d_i " + number(p.d_i) +
                                "; a larger d_i needs \"d_inc\" / --d-inc set too)");
  }
  if (!(std::isfinite(p.xi) && p.xi > 0)) throw std::invalid_argument("xi must be > 0 (got " + number(p.xi) + ")");
  cli::require_whole("--max-rows-per-pair (max_rows_per_pair)", cfg.plane.max_rows_per_pair, 1, 1000);
  // QoS durations (converted to nanoseconds) and the run's length: a negative value was taken
  // (a negative duration ran until a signal, as 0 does).
  cli::require_in("--deadline-ms (deadline_ms)", cfg.deadline_ms, cli::above(0, 1e9), "ms");
  cli::require_in("--lease-ms (lease_ms)", cfg.lease_ms, cli::above(0, 1e9), "ms");
  cli::require_in("--duration (duration_s), 0 until a signal,", cfg.duration_s, cli::within(0, 1e9), "s");
}

}  // namespace hqp::components
