// HLSP problem and solution files, as ../shared/spec/hlsp-format.md specifies
// (formats "hlsp/1" and "hlsp-solution/1"). The JSON library stays private to
// the implementation: callers only see Problem, Result and plain strings.
//
// Reading problems, beyond the spec:
//   - per level, an optional "row_ids": array of integers, one per row, copied
//     into Level::row_ids (stable row identities for time warm starts when rows
//     appear or disappear between control steps);
//   - "name" (problem and level) is optional; unknown fields are ignored so that
//     newer writers stay readable;
//   - the non-standard literals NaN, Infinity, -Infinity (written by Python's
//     json module) and numbers too large for a double are read as the
//     non-finite value, so that a NaN or an infinity in A is refused with a
//     message naming its level, row and field instead of a bare syntax error.
//     A string such as "NaN" is not a number and is refused as such.
//
// Writing solutions, beyond the spec (readers of the spec ignore them):
//   - "method": the solver that produced the line ("hcod", "svd", ...);
//   - "active": per level, the rows held at a bound, each as [row, side] with
//     side -1 (lower), 0 (equality), +1 (upper), as in hqp::ActiveRow;
//   - "lambda": per level, the multipliers of Result::lambda (written only
//     when asked: its size grows with the square of the number of levels).
// Numbers are written in the shortest form that reads back to the same double
// (at most 17 significant digits), so x, w and solve_us round-trip exactly.
// A non-finite number in x or w is written as null and read back as NaN.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "hqp/problem.hpp"
#include "hqp/result.hpp"

namespace hqp {

/// One problem of a file: the problem when it is valid, otherwise why not.
struct ProblemEntry {
  int line = 0;      ///< 1-based line where the problem's text starts (1 for a parsed string)
  std::string name;  ///< the problem's "name"; "line N" when it has none or is not JSON
  Problem problem;   ///< meaningful only when ok()
  /// Set when the problem is refused. error->message is complete, e.g.
  ///   level 2 ("hand"), row 3, field "A": row has 35 entries, expected n = 36
  /// Levels and rows are 0-based, as in hqp::validate(). For text that is not
  /// JSON, field is "json" and the message starts with "line N".
  std::optional<ValidationError> error;

  bool ok() const { return !error.has_value(); }
};

/// Parses one problem object (format "hlsp/1") and validates it with
/// hqp::validate(). Never throws. `line` is recorded in the entry and used
/// in messages about text that is not JSON.
ProblemEntry parseProblemJson(const std::string& json_text, int line = 1);

/// Parses the content of a problem file: either a single JSON object (which
/// may span many lines) or JSON Lines (one problem per line, blank lines
/// skipped). A line that is not JSON gives an entry with an error that names
/// the line; the other lines are still read. Never throws.
std::vector<ProblemEntry> parseProblemText(const std::string& text);

/// Reads a problem file (see parseProblemText). Returns false, with a message
/// in io_error, only when the file cannot be read.
bool readProblemFile(const std::string& path, std::vector<ProblemEntry>& entries, std::string& io_error);

/// One problem as a single line of JSON (no newline), for writing test data
/// and trajectories; infinite bounds are written as null, row_ids when present.
std::string formatProblemJson(const Problem& problem);

/// One line of a solution file.
struct Solution {
  std::string name;
  std::string status = "optimal";  ///< toString(Status) of the solve, or "invalid_input"
  std::string message;             ///< written when status is not "optimal"
  Eigen::VectorXd x;
  std::vector<Eigen::VectorXd> w;  ///< per level, per row: a_i x - clamp(a_i x, lb_i, ub_i)
  int iterations = 0;
  double solve_us = 0;
  // Extensions (see the top of this file); empty ones are not written.
  std::string method;
  std::vector<std::vector<ActiveRow>> active;
  std::vector<Eigen::VectorXd> lambda;
};

/// The solution line of a solve: status, message, x, w, active set and
/// lambda copied from the result, solve_us = result.timings.total_us.
Solution solutionFromResult(const std::string& name, const Result& result, const std::string& method = "");

/// A solution as one line of JSON (no newline), fields in the spec's order:
/// format, name, status, [message], x, w, iterations, solve_us, then extensions.
/// Lambda is written only when write_lambda is true.
std::string formatSolutionJson(const Solution& solution, bool write_lambda = false);

/// Parses one solution line (format "hlsp-solution/1"). Returns nullopt and a
/// message in *error (when given) if the line is not a valid solution.
std::optional<Solution> parseSolutionJson(const std::string& json_line, std::string* error = nullptr);

/// Reads a solution file (JSON Lines, blank lines skipped). Returns false with
/// a message naming the line in `error` when the file cannot be read or a line
/// is not a valid solution.
bool readSolutionFile(const std::string& path, std::vector<Solution>& solutions, std::string& error);

}  // namespace hqp
