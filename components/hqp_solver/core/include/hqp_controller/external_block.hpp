// An external constraint block as the controller sees it: a DDS-free copy of a ConstraintBlock
// (docs/dds.md), columns in the wire order of the variables, and its validation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hqp::controller {

struct ExternalBlock {
  std::string id;
  std::uint64_t state_seq = 0;
  int level = -1;          // index (0 = highest) or -1
  std::string level_name;  // "" when not given
  int rows = 0, cols = 0;
  std::vector<double> J;   // rows * cols, row-major, wire column order
  std::vector<double> lb, ub;
  std::vector<std::string> row_names;  // empty or rows entries
};

// Why a block cannot be used. `kind` is the reason without its numbers (logs are printed once
// per distinct kind and block), `text` the full reason for diagnostics.
struct BlockProblem {
  std::string kind;
  std::string text;
  bool empty() const { return kind.empty(); }
};

// Sizes, NaN/inf in J, NaN in the bounds, lb > ub, lb = +inf or ub = -inf; `n` is the solver's
// variable count.
BlockProblem checkBlock(const ExternalBlock& block, int n);

// Stable id of a row (Level::row_ids) from its owner and label: the warm start follows a row by
// this id when rows of a block appear or disappear between cycles.
std::int64_t rowId(const std::string& owner, const std::string& label);
std::int64_t rowId(const std::string& owner, int index);

}  // namespace hqp::controller
