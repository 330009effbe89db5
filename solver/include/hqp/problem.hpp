// Hierarchical least-squares program (HLSP): a stack of levels, highest
// priority first; level k holds rows lb_k <= A_k u <= ub_k.
// An equality row has lb == ub; an infinite side (+-inf) makes it one-sided.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hqp {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One priority level. Rows are dense; a row with a single non-zero entry is
/// recognised by the solvers as a simple bound (joint limit) and handled cheaply.
struct Level {
  std::string name;
  Eigen::MatrixXd A;   ///< rows x n
  Eigen::VectorXd lb;  ///< -inf for no lower bound
  Eigen::VectorXd ub;  ///< +inf for no upper bound
  /// Optional stable identifiers of the rows (same length as lb), used to carry
  /// the active set across solves when rows appear or disappear (a collision
  /// pair coming into range). Empty: rows are identified by their index.
  /// Unique within the level (the file reader refuses duplicates; the solver
  /// matches an id to the first row that has it).
  std::vector<std::int64_t> row_ids;

  Level() = default;
  Level(std::string level_name, int n) : name(std::move(level_name)), A(0, n), lb(0), ub(0) {}

  int rows() const { return static_cast<int>(A.rows()); }
  bool isEquality(int i) const { return lb[i] == ub[i]; }

  /// Appends a row (allocates: call between solves, not inside the control loop's hot path).
  void addRow(const Eigen::Ref<const Eigen::RowVectorXd>& a, double lower, double upper,
              std::optional<std::int64_t> id = std::nullopt);
  /// Removes row i, keeping the order of the others.
  void removeRow(int i);
};

struct Problem {
  std::string name;
  int n = 0;  ///< number of variables
  std::vector<Level> levels;

  int totalRows() const;
};

/// What is wrong with a problem, and where (level, row, field). Level and row
/// are 0-based here; messages print them 0-based too, with the level's name.
struct ValidationError {
  int level = -1;  ///< -1 when the error is not about a level
  int row = -1;    ///< -1 when the error is not about a row
  std::string field;  ///< "n", "A", "lb", "ub", "levels", "row_ids"
  std::string message;
};

/// Checks sizes, NaN/inf in A, NaN in bounds, lb > ub, lb = +inf, ub = -inf,
/// and that the solvers' workspace for n and the row count (about ten n x n
/// matrices) fits in this machine's memory.
/// With check_entries = false, everything but the entries of A (a caller that
/// reads A anyway can see a non-finite entry in its row norms, then call again).
std::optional<ValidationError> validate(const Problem& problem, bool check_entries = true);

}  // namespace hqp
