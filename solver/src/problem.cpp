#include "hqp/problem.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

namespace hqp {

void Level::addRow(const Eigen::Ref<const Eigen::RowVectorXd>& a, double lower, double upper,
                   std::optional<std::int64_t> id) {
  const Eigen::Index m = A.rows();
  A.conservativeResize(m + 1, a.size());
  A.row(m) = a;
  lb.conservativeResize(m + 1);
  ub.conservativeResize(m + 1);
  lb[m] = lower;
  ub[m] = upper;
  if (id.has_value() || !row_ids.empty()) {
    // Once one row has an id, every row gets one (missing ones get -1 - index).
    while (static_cast<Eigen::Index>(row_ids.size()) < m) row_ids.push_back(-1 - static_cast<std::int64_t>(row_ids.size()));
    row_ids.push_back(id.value_or(-1 - static_cast<std::int64_t>(m)));
  }
}

void Level::removeRow(int i) {
  const Eigen::Index m = A.rows();
  const Eigen::Index tail = m - i - 1;
  if (tail > 0) {
    A.middleRows(i, tail) = A.bottomRows(tail).eval();
    lb.segment(i, tail) = lb.tail(tail).eval();
    ub.segment(i, tail) = ub.tail(tail).eval();
  }
  A.conservativeResize(m - 1, A.cols());
  lb.conservativeResize(m - 1);
  ub.conservativeResize(m - 1);
  if (!row_ids.empty()) row_ids.erase(row_ids.begin() + i);
}

int Problem::totalRows() const {
  int total = 0;
  for (const Level& level : levels) total += level.rows();
  return total;
}

namespace {
std::string where(const Problem& p, int k) {
  std::ostringstream os;
  os << "level " << k;
  if (!p.levels[k].name.empty()) os << " (\"" << p.levels[k].name << "\")";
  return os.str();
}

/// This machine's physical memory in bytes (0 when it cannot be told).
double physicalMemoryBytes() {
#if defined(__unix__) || defined(__APPLE__)
  static const double bytes = [] {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
  }();
  return bytes;
#else
  return 0.0;
#endif
}

/// The HCOD solver's workspace in bytes (the largest of the methods'), from its
/// sizing in hcod/workspace.cpp: eight n x n matrices (the basis Y and the
/// scratch of its reflections), per block an n x n L and a W of up to rows x
/// rows, and about eight copies of the rows (rows x n; n x n at least for
/// the implicit replay's two).
double workspaceBytesEstimate(const Problem& p) {
  const double n = p.n;
  double rows = 0;
  for (const Level& L : p.levels) rows += static_cast<double>(L.A.rows());
  const double blocks = 2.0 * static_cast<double>(p.levels.size()) + 1.0;
  return 8.0 * (8.0 * n * n + blocks * (n * n + rows * rows) + 2.0 * std::max(rows, n) * n + 6.0 * rows * n);
}

}  // namespace

std::optional<ValidationError> validate(const Problem& p, bool check_entries) {
  auto fail = [&](int level, int row, const char* field, const std::string& what) {
    std::ostringstream os;
    if (level >= 0) os << where(p, level);
    if (row >= 0) os << ", row " << row;
    if (level >= 0 || row >= 0) os << ", ";
    os << "field \"" << field << "\": " << what;
    return ValidationError{level, row, field, os.str()};
  };
  if (p.n < 1) return fail(-1, -1, "n", "must be at least 1, got " + std::to_string(p.n));
  if (p.levels.empty()) return fail(-1, -1, "levels", "a problem needs at least one level");
  // A size no allocation can serve is refused here, with its reason, instead
  // of failing inside the solver (std::bad_alloc) or being killed for memory.
  if (const double need = workspaceBytesEstimate(p), have = physicalMemoryBytes(); have > 0 && need > have) {
    std::ostringstream os;
    os.precision(3);
    os << "n = " << p.n << " needs about " << need / 1e9 << " GB of solver workspace (n x n matrices per level), more than this machine's "
       << have / 1e9 << " GB of memory";
    return fail(-1, -1, "n", os.str());
  }
  for (int k = 0; k < static_cast<int>(p.levels.size()); ++k) {
    const Level& L = p.levels[k];
    const Eigen::Index m = L.A.rows();
    if (m > 0 && L.A.cols() != p.n)
      return fail(k, 0, "A", "rows have " + std::to_string(L.A.cols()) + " entries, expected n = " + std::to_string(p.n));
    if (L.lb.size() != m)
      return fail(k, -1, "lb", "has " + std::to_string(L.lb.size()) + " entries for " + std::to_string(m) + " rows");
    if (L.ub.size() != m)
      return fail(k, -1, "ub", "has " + std::to_string(L.ub.size()) + " entries for " + std::to_string(m) + " rows");
    if (!L.row_ids.empty() && static_cast<Eigen::Index>(L.row_ids.size()) != m)
      return fail(k, -1, "row_ids", "has " + std::to_string(L.row_ids.size()) + " entries for " + std::to_string(m) + " rows");
    // Fast path, vectorised: 0 * x is NaN exactly when x is not finite; the
    // comparisons are false with a NaN. Row by row only to name the culprit.
    const bool all_finite = m == 0 || !check_entries || !std::isnan((L.A.array() * 0.0).sum());
    const bool bounds_ok = m == 0 || ((L.lb.array() <= L.ub.array()) && (L.lb.array() < kInf) &&
                                      (L.ub.array() > -kInf)).all();
    if (all_finite && bounds_ok) continue;
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = 0; !all_finite && j < p.n; ++j) {
        if (!std::isfinite(L.A(i, j))) {
          std::ostringstream os;
          os << "entry " << j << " is " << L.A(i, j) << " (must be finite)";
          return fail(k, static_cast<int>(i), "A", os.str());
        }
      }
      const double lo = L.lb[i], hi = L.ub[i];
      if (std::isnan(lo)) return fail(k, static_cast<int>(i), "lb", "is NaN");
      if (std::isnan(hi)) return fail(k, static_cast<int>(i), "ub", "is NaN");
      if (lo == kInf) return fail(k, static_cast<int>(i), "lb", "is +infinity");
      if (hi == -kInf) return fail(k, static_cast<int>(i), "ub", "is -infinity");
      if (lo > hi) {
        std::ostringstream os;
        os << "lb = " << lo << " is greater than ub = " << hi;
        return fail(k, static_cast<int>(i), "lb", os.str());
      }
    }
  }
  return std::nullopt;
}

}  // namespace hqp
