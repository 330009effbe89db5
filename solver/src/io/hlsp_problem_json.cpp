// Problem files (format "hlsp/1"): parsing with messages that name level, row
// and field, single-object or JSON Lines files, and a one-line writer.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hqp/hlsp_json.hpp"

namespace hqp {
namespace {

using json = nlohmann::json;

// The non-standard literals NaN / Infinity / -Infinity and overflowing numbers
// are rewritten into these strings before a second parse (see markNonFinite).
// They start with U+0001, which a JSON string can only hold escaped, so
// ordinary text never collides with them by accident.
const std::string kNaNMark = "\x01nonfinite:nan";
const std::string kPosInfMark = "\x01nonfinite:+inf";
const std::string kNegInfMark = "\x01nonfinite:-inf";

std::string markLiteral(const std::string& mark) { return "\"\\u0001" + mark.substr(1) + "\""; }

bool startsWith(const std::string& s, std::size_t i, const char* prefix) {
  return s.compare(i, std::strlen(prefix), prefix) == 0;
}

// Rewrites, outside strings, NaN, Infinity, -Infinity and numbers that overflow
// a double into marker strings, keeping every line where it was.
std::string markNonFinite(const std::string& text) {
  std::string out;
  out.reserve(text.size() + 64);
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) out += text[++i];
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') { in_string = true; out += c; continue; }
    if (startsWith(text, i, "NaN")) { out += markLiteral(kNaNMark); i += 2; continue; }
    if (startsWith(text, i, "Infinity")) { out += markLiteral(kPosInfMark); i += 7; continue; }
    if (startsWith(text, i, "-Infinity")) { out += markLiteral(kNegInfMark); i += 8; continue; }
    if (c == '-' || (c >= '0' && c <= '9')) {
      std::size_t j = i;
      while (j < text.size() && (std::isdigit(static_cast<unsigned char>(text[j])) || std::strchr("+-.eE", text[j]))) ++j;
      const std::string token = text.substr(i, j - i);
      errno = 0;
      const double v = std::strtod(token.c_str(), nullptr);
      if (errno == ERANGE && std::isinf(v)) out += markLiteral(v > 0 ? kPosInfMark : kNegInfMark);
      else out += token;
      i = j - 1;
      continue;
    }
    out += c;
  }
  return out;
}

// A parse failure: the library's explanation and where (0-based byte, or npos).
struct SyntaxError {
  std::string what;
  std::size_t byte = std::string::npos;
};

std::string cleanWhat(const json::exception& e) {
  // "[json.exception.parse_error.101] parse error at line 1, column 3: syntax error ..."
  // keeps the explanation only: the caller says where, in file coordinates.
  std::string what = e.what();
  const std::size_t bracket = what.find("] ");
  if (bracket != std::string::npos) what = what.substr(bracket + 2);
  const std::size_t column = what.find("column ");
  const std::size_t colon = column == std::string::npos ? column : what.find(": ", column);
  if (colon != std::string::npos) what = what.substr(colon + 2);
  return what;
}

std::optional<json> parseTolerant(const std::string& text, SyntaxError& error) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    error = {cleanWhat(e), e.byte > 0 ? e.byte - 1 : 0};
  } catch (const json::exception& e) {  // number overflow (out_of_range.406)
    error = {cleanWhat(e), std::string::npos};
  }
  const std::string marked = markNonFinite(text);
  if (marked != text) {
    try {
      return json::parse(marked);
    } catch (const json::exception&) {
      // report the error of the text as written
    }
  }
  return std::nullopt;
}

std::string syntaxMessage(const std::string& text, int first_line, const SyntaxError& e) {
  std::ostringstream os;
  if (e.byte == std::string::npos || e.byte > text.size()) {
    os << "line " << first_line;
  } else {
    int line = first_line;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < e.byte; ++i)
      if (text[i] == '\n') { ++line; line_start = i + 1; }
    os << "line " << line << ", column " << (e.byte - line_start + 1);
  }
  os << ": not valid JSON: " << e.what;
  return os.str();
}

// Where an error is, printed as hqp::validate() prints it.
struct Where {
  int level = -1;
  std::string level_name;
  int row = -1;
};

// Thrown inside the parser only, caught by fromJson.
struct Refused {
  ValidationError error;
};

[[noreturn]] void refuse(const Where& at, const std::string& field, const std::string& what) {
  std::ostringstream os;
  if (at.level >= 0) {
    os << "level " << at.level;
    if (!at.level_name.empty()) os << " (\"" << at.level_name << "\")";
    os << ", ";
  }
  if (at.row >= 0) os << "row " << at.row << ", ";
  os << "field \"" << field << "\": " << what;
  throw Refused{ValidationError{at.level, at.row, field, os.str()}};
}

// A short description of a JSON value for messages: `string "NaN"`, `null`, ...
std::string describe(const json& v) {
  if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    if (s == kNaNMark) return "NaN";
    if (s == kPosInfMark) return "Infinity";
    if (s == kNegInfMark) return "-Infinity";
    return "string " + (s.size() > 40 ? json(s.substr(0, 40) + "...").dump() : v.dump());
  }
  if (v.is_null()) return "null";
  if (v.is_boolean()) return std::string("boolean ") + (v.get<bool>() ? "true" : "false");
  if (v.is_array()) return "an array of " + std::to_string(v.size()) + " entries";
  if (v.is_object()) return "an object";
  return "number " + v.dump();
}

const json& require(const json& object, const char* field, const Where& at) {
  const auto it = object.find(field);
  if (it == object.end()) refuse(at, field, "missing field");
  return *it;
}

// A number, a marked non-finite literal, or (when allowed) null.
std::optional<double> toNumber(const json& v) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    if (s == kNaNMark) return std::numeric_limits<double>::quiet_NaN();
    if (s == kPosInfMark) return kInf;
    if (s == kNegInfMark) return -kInf;
  }
  return std::nullopt;
}

std::int64_t toInteger(const json& v, const Where& at, const char* field) {
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      refuse(at, field, "integer " + v.dump() + " is too large");
    return static_cast<std::int64_t>(v.get<std::uint64_t>());
  }
  if (v.is_number_integer()) return v.get<std::int64_t>();
  refuse(at, field, "expected an integer, got " + describe(v));
}

Level readLevel(const json& v, int k, int n) {
  Where at{k, "", -1};
  if (!v.is_object()) refuse(at, "levels", "expected a level object, got " + describe(v));
  Level level;
  if (const auto it = v.find("name"); it != v.end()) {
    if (!it->is_string()) refuse(at, "name", "expected a string, got " + describe(*it));
    level.name = it->get<std::string>();
    at.level_name = level.name;
  }

  const json& A = require(v, "A", at);
  if (!A.is_array()) refuse(at, "A", "expected an array of rows, got " + describe(A));
  const int m = static_cast<int>(A.size());
  level.A.resize(m, n);
  for (int i = 0; i < m; ++i) {
    const Where row_at{k, level.name, i};
    const json& row = A[i];
    if (!row.is_array()) refuse(row_at, "A", "expected a row of n = " + std::to_string(n) + " numbers, got " + describe(row));
    if (static_cast<int>(row.size()) != n)
      refuse(row_at, "A", "row has " + std::to_string(row.size()) + " entries, expected n = " + std::to_string(n));
    for (int j = 0; j < n; ++j) {
      const std::optional<double> x = toNumber(row[j]);
      if (!x) refuse(row_at, "A", "entry " + std::to_string(j) + " is " + describe(row[j]) + ", expected a number");
      level.A(i, j) = *x;
    }
  }

  // lb and ub: one number per row, null for the missing side.
  auto readBounds = [&](const char* field, double null_value, Eigen::VectorXd& out) {
    const json& b = require(v, field, at);
    if (!b.is_array()) refuse(at, field, "expected an array of numbers or null, got " + describe(b));
    if (static_cast<int>(b.size()) != m)
      refuse(at, field, "has " + std::to_string(b.size()) + " entries for " + std::to_string(m) + " rows of A");
    out.resize(m);
    for (int i = 0; i < m; ++i) {
      if (b[i].is_null()) { out[i] = null_value; continue; }
      const std::optional<double> x = toNumber(b[i]);
      if (!x) refuse(Where{k, level.name, i}, field, "expected a number or null, got " + describe(b[i]));
      out[i] = *x;
    }
  };
  readBounds("lb", -kInf, level.lb);
  readBounds("ub", kInf, level.ub);

  if (const auto it = v.find("row_ids"); it != v.end()) {
    if (!it->is_array()) refuse(at, "row_ids", "expected an array of integers, got " + describe(*it));
    if (static_cast<int>(it->size()) != m)
      refuse(at, "row_ids", "has " + std::to_string(it->size()) + " entries for " + std::to_string(m) + " rows of A");
    for (int i = 0; i < m; ++i) level.row_ids.push_back(toInteger((*it)[i], Where{k, level.name, i}, "row_ids"));
    // Ids carry the active set from one problem to the next (a row found by its
    // id): two rows with one id would make that ambiguous.
    std::vector<std::pair<std::int64_t, int>> sorted;
    sorted.reserve(m);
    for (int i = 0; i < m; ++i) sorted.emplace_back(level.row_ids[i], i);
    std::sort(sorted.begin(), sorted.end());
    for (int i = 1; i < m; ++i)
      if (sorted[i].first == sorted[i - 1].first)
        refuse(Where{k, level.name, sorted[i].second}, "row_ids",
               "id " + std::to_string(sorted[i].first) + " is also the id of row " + std::to_string(sorted[i - 1].second));
  }
  return level;
}

ProblemEntry fromJson(const json& doc, int line) {
  ProblemEntry entry;
  entry.line = line;
  entry.name = "line " + std::to_string(line);
  try {
    const Where top;
    if (!doc.is_object()) refuse(top, "format", "expected a problem object, got " + describe(doc));
    Problem& p = entry.problem;
    // The name first, so that every later error is reported under it.
    if (const auto it = doc.find("name"); it != doc.end()) {
      if (!it->is_string()) refuse(top, "name", "expected a string, got " + describe(*it));
      p.name = it->get<std::string>();
      if (!p.name.empty()) entry.name = p.name;
    }
    const json& format = require(doc, "format", top);
    if (!format.is_string() || format.get<std::string>() != "hlsp/1")
      refuse(top, "format", "is " + describe(format) + ", expected \"hlsp/1\"");
    const std::int64_t n = toInteger(require(doc, "n", top), top, "n");
    if (n < 1) refuse(top, "n", "must be at least 1, got " + std::to_string(n));
    if (n > std::numeric_limits<int>::max()) refuse(top, "n", "is too large: " + std::to_string(n));
    p.n = static_cast<int>(n);
    const json& levels = require(doc, "levels", top);
    if (!levels.is_array()) refuse(top, "levels", "expected an array of levels, got " + describe(levels));
    for (std::size_t k = 0; k < levels.size(); ++k) p.levels.push_back(readLevel(levels[k], static_cast<int>(k), p.n));
    // Semantics (NaN/inf in A, lb > ub, at least one level, ...) in one place for every caller.
    entry.error = validate(p);
  } catch (const Refused& r) {
    entry.error = r.error;
  } catch (const json::exception& e) {  // should not happen: every access is type-checked
    entry.error = ValidationError{-1, -1, "json", std::string("unexpected JSON error: ") + e.what()};
  }
  return entry;
}

ProblemEntry notJson(const std::string& text, int line, const SyntaxError& e) {
  ProblemEntry entry;
  entry.line = line;
  entry.name = "line " + std::to_string(line);
  entry.error = ValidationError{-1, -1, "json", syntaxMessage(text, line, e)};
  return entry;
}

bool isBlank(const std::string& s) { return s.find_first_not_of(" \t\r\n") == std::string::npos; }

nlohmann::ordered_json boundsToJson(const Eigen::VectorXd& b) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    if (std::isinf(b[i])) out.push_back(nullptr);
    else out.push_back(b[i]);
  }
  return out;
}

}  // namespace

ProblemEntry parseProblemJson(const std::string& json_text, int line) {
  SyntaxError e;
  const std::optional<json> doc = parseTolerant(json_text, e);
  return doc ? fromJson(*doc, line) : notJson(json_text, line, e);
}

std::vector<ProblemEntry> parseProblemText(const std::string& text_in) {
  // A UTF-8 byte order mark is allowed at the start and ignored.
  const std::string text = startsWith(text_in, 0, "\xEF\xBB\xBF") ? text_in.substr(3) : text_in;
  std::vector<std::string> lines;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) lines.push_back(l);
  int first_line = 0;
  while (first_line < static_cast<int>(lines.size()) && isBlank(lines[first_line])) ++first_line;
  if (first_line == static_cast<int>(lines.size())) return {};

  // One JSON document (possibly pretty-printed over many lines)?
  SyntaxError doc_error;
  if (const std::optional<json> doc = parseTolerant(text, doc_error)) return {fromJson(*doc, first_line + 1)};

  // Otherwise JSON Lines, if at least one line holds a JSON object by itself;
  // if none does, the file is one broken document: report its syntax error.
  std::vector<ProblemEntry> entries;
  bool any_object = false;
  for (int i = first_line; i < static_cast<int>(lines.size()); ++i) {
    if (isBlank(lines[i])) continue;
    SyntaxError e;
    const std::optional<json> doc = parseTolerant(lines[i], e);
    any_object = any_object || (doc && doc->is_object());
    entries.push_back(doc ? fromJson(*doc, i + 1) : notJson(lines[i], i + 1, e));
  }
  if (!any_object) {
    // The error position is counted in the whole text, from its line 1; the
    // entry stands for the problem that starts at the first non-blank line.
    ProblemEntry entry = notJson(text, 1, doc_error);
    entry.line = first_line + 1;
    entry.name = "line " + std::to_string(entry.line);
    return {entry};
  }
  return entries;
}

bool readProblemFile(const std::string& path, std::vector<ProblemEntry>& entries, std::string& io_error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    io_error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) {
    io_error = "cannot read " + path;
    return false;
  }
  entries = parseProblemText(content.str());
  return true;
}

std::string formatProblemJson(const Problem& problem) {
  nlohmann::ordered_json doc;
  doc["format"] = "hlsp/1";
  doc["name"] = problem.name;
  doc["n"] = problem.n;
  doc["levels"] = nlohmann::ordered_json::array();
  for (const Level& level : problem.levels) {
    nlohmann::ordered_json l;
    l["name"] = level.name;
    l["A"] = nlohmann::ordered_json::array();
    for (int i = 0; i < level.rows(); ++i) {
      std::vector<double> row(static_cast<std::size_t>(level.A.cols()));
      for (Eigen::Index j = 0; j < level.A.cols(); ++j) row[static_cast<std::size_t>(j)] = level.A(i, j);
      l["A"].push_back(row);
    }
    l["lb"] = boundsToJson(level.lb);
    l["ub"] = boundsToJson(level.ub);
    if (!level.row_ids.empty()) l["row_ids"] = level.row_ids;
    doc["levels"].push_back(std::move(l));
  }
  return doc.dump();
}

}  // namespace hqp
