// Solution files (format "hlsp-solution/1"): one line per problem, writer and reader.
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "hqp/hlsp_json.hpp"

namespace hqp {
namespace {

// ordered_json keeps the spec's field order (plain json sorts keys).
using ojson = nlohmann::ordered_json;
using json = nlohmann::json;

// nlohmann writes a double in the shortest form that reads back to the same
// value (Grisu2, at most 17 significant digits) and a non-finite one as null.
ojson vectorToJson(const Eigen::VectorXd& v) {
  ojson out = ojson::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

ojson levelsToJson(const std::vector<Eigen::VectorXd>& per_level) {
  ojson out = ojson::array();
  for (const Eigen::VectorXd& v : per_level) out.push_back(vectorToJson(v));
  return out;
}

// Thrown by the reader's helpers, caught by parseSolutionJson.
struct Bad {
  std::string what;
};

const json& field(const json& doc, const char* name) {
  const auto it = doc.find(name);
  if (it == doc.end()) throw Bad{std::string("missing field \"") + name + "\""};
  return *it;
}

Eigen::VectorXd vectorFromJson(const json& v, const std::string& what) {
  if (!v.is_array()) throw Bad{"field \"" + what + "\": expected an array of numbers"};
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i].is_null()) out[static_cast<Eigen::Index>(i)] = std::numeric_limits<double>::quiet_NaN();
    else if (v[i].is_number()) out[static_cast<Eigen::Index>(i)] = v[i].get<double>();
    else throw Bad{"field \"" + what + "\", entry " + std::to_string(i) + ": expected a number or null"};
  }
  return out;
}

std::vector<Eigen::VectorXd> levelsFromJson(const json& v, const char* what) {
  if (!v.is_array()) throw Bad{std::string("field \"") + what + "\": expected an array of arrays"};
  std::vector<Eigen::VectorXd> out;
  for (std::size_t k = 0; k < v.size(); ++k) out.push_back(vectorFromJson(v[k], std::string(what) + "[" + std::to_string(k) + "]"));
  return out;
}

std::string stringField(const json& doc, const char* name) {
  const json& v = field(doc, name);
  if (!v.is_string()) throw Bad{std::string("field \"") + name + "\": expected a string"};
  return v.get<std::string>();
}

}  // namespace

Solution solutionFromResult(const std::string& name, const Result& result, const std::string& method) {
  Solution s;
  s.name = name;
  s.status = toString(result.status);
  if (result.status != Status::Optimal) s.message = result.message;
  s.x = result.u;
  s.w = result.w;
  s.iterations = result.iterations;
  s.solve_us = result.timings.total_us;
  s.method = method;
  s.active = result.active;
  s.lambda = result.lambda;
  return s;
}

std::string formatSolutionJson(const Solution& s, bool write_lambda) {
  ojson doc;
  doc["format"] = "hlsp-solution/1";
  doc["name"] = s.name;
  doc["status"] = s.status;
  // The spec asks for a message whenever the status is not optimal.
  if (s.status != "optimal") doc["message"] = s.message.empty() ? s.status : s.message;
  doc["x"] = vectorToJson(s.x);
  doc["w"] = levelsToJson(s.w);
  doc["iterations"] = s.iterations;
  doc["solve_us"] = s.solve_us;
  if (!s.method.empty()) doc["method"] = s.method;
  if (!s.active.empty()) {
    ojson active = ojson::array();
    for (const std::vector<ActiveRow>& level : s.active) {
      ojson rows = ojson::array();
      for (const ActiveRow& a : level) rows.push_back(ojson::array({a.row, static_cast<int>(a.side)}));
      active.push_back(std::move(rows));
    }
    doc["active"] = std::move(active);
  }
  if (write_lambda && !s.lambda.empty()) doc["lambda"] = levelsToJson(s.lambda);
  return doc.dump();
}

std::optional<Solution> parseSolutionJson(const std::string& json_line, std::string* error) {
  try {
    const json doc = json::parse(json_line);
    if (!doc.is_object()) throw Bad{"expected a solution object"};
    if (stringField(doc, "format") != "hlsp-solution/1") throw Bad{"field \"format\": expected \"hlsp-solution/1\""};
    Solution s;
    s.name = stringField(doc, "name");
    s.status = stringField(doc, "status");
    if (doc.contains("message")) s.message = stringField(doc, "message");
    s.x = vectorFromJson(field(doc, "x"), "x");
    s.w = levelsFromJson(field(doc, "w"), "w");
    const json& it = field(doc, "iterations");
    if (!it.is_number_integer()) throw Bad{"field \"iterations\": expected an integer"};
    s.iterations = it.get<int>();
    const json& us = field(doc, "solve_us");
    if (!us.is_number()) throw Bad{"field \"solve_us\": expected a number"};
    s.solve_us = us.get<double>();
    if (doc.contains("method")) s.method = stringField(doc, "method");
    if (const auto a = doc.find("active"); a != doc.end()) {
      if (!a->is_array()) throw Bad{"field \"active\": expected an array per level"};
      for (const json& level : *a) {
        if (!level.is_array()) throw Bad{"field \"active\": expected an array per level"};
        std::vector<ActiveRow> rows;
        for (const json& r : level) {
          if (!r.is_array() || r.size() != 2 || !r[0].is_number_integer() || !r[1].is_number_integer() ||
              r[1].get<int>() < -1 || r[1].get<int>() > 1)
            throw Bad{"field \"active\": expected [row, side] with side -1, 0 or 1"};
          rows.push_back(ActiveRow{r[0].get<int>(), static_cast<BoundSide>(r[1].get<int>())});
        }
        s.active.push_back(std::move(rows));
      }
    }
    if (const auto l = doc.find("lambda"); l != doc.end()) s.lambda = levelsFromJson(*l, "lambda");
    return s;
  } catch (const Bad& b) {
    if (error) *error = b.what;
  } catch (const json::exception& e) {
    if (error) *error = std::string("not valid JSON: ") + e.what();
  }
  return std::nullopt;
}

bool readSolutionFile(const std::string& path, std::vector<Solution>& solutions, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  solutions.clear();
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::string why;
    std::optional<Solution> s = parseSolutionJson(line, &why);
    if (!s) {
      error = path + ", line " + std::to_string(line_number) + ": " + why;
      return false;
    }
    solutions.push_back(std::move(*s));
  }
  return true;
}

}  // namespace hqp
