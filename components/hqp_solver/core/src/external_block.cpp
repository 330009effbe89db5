#include "hqp_controller/external_block.hpp"

#include <cmath>
#include <sstream>

namespace hqp::controller {

namespace {
BlockProblem problem(const char* kind, const std::string& detail) { return {kind, std::string(kind) + ": " + detail}; }
}  // namespace

// Messages are formatted only on failure: a good block is checked without allocating.
BlockProblem checkBlock(const ExternalBlock& b, int n) {
  if (b.cols != n) {
    std::ostringstream os;
    os << "cols = " << b.cols << ", the solver has " << n << " variables";
    return problem("wrong column count", os.str());
  }
  const size_t rows = static_cast<size_t>(b.rows);
  if (b.rows < 0 || b.J.size() != rows * static_cast<size_t>(b.cols)) {
    std::ostringstream os;
    os << "J has " << b.J.size() << " values for rows * cols = " << b.rows << " * " << b.cols;
    return problem("wrong size", os.str());
  }
  if (b.lb.size() != rows || b.ub.size() != rows) {
    std::ostringstream os;
    os << "lb/ub have " << b.lb.size() << "/" << b.ub.size() << " values for " << b.rows << " rows";
    return problem("wrong size", os.str());
  }
  if (!b.row_names.empty() && b.row_names.size() != rows) {
    std::ostringstream os;
    os << b.row_names.size() << " row names for " << b.rows << " rows";
    return problem("wrong size", os.str());
  }
  for (size_t i = 0; i < b.J.size(); ++i) {
    if (!std::isfinite(b.J[i])) {
      std::ostringstream os;
      os << "J[" << i / static_cast<size_t>(b.cols) << "][" << i % static_cast<size_t>(b.cols) << "] = " << b.J[i];
      return problem("non-finite J", os.str());
    }
  }
  for (size_t r = 0; r < rows; ++r) {
    if (std::isnan(b.lb[r]) || std::isnan(b.ub[r])) {
      std::ostringstream os;
      os << "row " << r << ": lb = " << b.lb[r] << ", ub = " << b.ub[r];
      return problem("NaN bound", os.str());
    }
    if (b.lb[r] > b.ub[r]) {
      std::ostringstream os;
      os << "row " << r << ": lb = " << b.lb[r] << " > ub = " << b.ub[r];
      return problem("lb > ub", os.str());
    }
    if (b.lb[r] == INFINITY || b.ub[r] == -INFINITY) {
      std::ostringstream os;
      os << "row " << r << ": lb = " << b.lb[r] << ", ub = " << b.ub[r];
      return problem("infeasible bound", os.str());
    }
  }
  return {};
}

namespace {
// FNV-1a, 64 bits: no allocation, stable across runs and hosts.
std::uint64_t fnv(std::uint64_t h, const std::string& s) {
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}
constexpr std::uint64_t kFnvBasis = 14695981039346656037ull;
}  // namespace

std::int64_t rowId(const std::string& owner, const std::string& label) {
  std::uint64_t h = fnv(kFnvBasis, owner);
  h = (h ^ '/') * 1099511628211ull;
  return static_cast<std::int64_t>(fnv(h, label) >> 1);  // >= 0: negative ids are the solver's
}

std::int64_t rowId(const std::string& owner, int index) {
  std::uint64_t h = fnv(kFnvBasis, owner);
  h = (h ^ '#') * 1099511628211ull;
  for (int s = 0; s < 32; s += 8) h = (h ^ static_cast<unsigned>((index >> s) & 0xff)) * 1099511628211ull;
  return static_cast<std::int64_t>(h >> 1);
}

}  // namespace hqp::controller
