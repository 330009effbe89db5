#include "kkt_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sign_constrained_lsq.hpp"

namespace hqp::test {

namespace {

/// |v - bound| within tolerance * (1 + |bound|); never true for an infinite bound.
bool nearBound(double v, double bound, double tolerance) {
  return std::isfinite(bound) && std::abs(v - bound) <= tolerance * (1.0 + std::abs(bound));
}

/// heldRows, with the slacks at u (slacksAt) given.
std::vector<HeldRow> heldRowsAt(const Problem& problem, const std::vector<Eigen::VectorXd>& w, int last,
                                const Eigen::VectorXd& u, const KktOptions& options) {
  std::vector<HeldRow> held;
  for (int j = 0; j < last; ++j) {
    const Level& L = problem.levels[j];
    for (int i = 0; i < L.rows(); ++i) {
      const double v = L.A.row(i).dot(u);
      const bool at_upper = nearBound(v, L.ub[i], options.active_tolerance);
      const bool at_lower = nearBound(v, L.lb[i], options.active_tolerance);
      const bool frozen = L.isEquality(i) || (at_upper && at_lower) ||
                          (w[j][i] > 0 && !at_upper) || (w[j][i] < 0 && !at_lower);
      if (frozen) held.push_back({j, i, 0});
      else if (at_upper) held.push_back({j, i, 1});
      else if (at_lower) held.push_back({j, i, -1});
    }
  }
  return held;
}

/// Stationarity of one level: find multipliers for the rows of levels 0..last-1
/// held at u such that gradient + sum A_j^T lambda_j = 0, with the signs of the header.
KktLevelReport certifyLevel(const Problem& problem, const std::vector<Eigen::VectorXd>& w, int last,
                            const Eigen::VectorXd& gradient, double scale, const Eigen::VectorXd& u,
                            const KktOptions& options) {
  KktLevelReport report;
  report.level = last;
  report.scale = scale;
  const std::vector<HeldRow> held = heldRowsAt(problem, w, last, u, options);
  Eigen::MatrixXd G(problem.n, held.size());
  std::vector<bool> nonnegative(held.size());
  for (std::size_t c = 0; c < held.size(); ++c) {
    // lambda >= 0 at an upper bound, <= 0 at a lower one: the column carries the sign.
    const double sign = held[c].side < 0 ? -1.0 : 1.0;
    G.col(c) = sign * problem.levels[held[c].level].A.row(held[c].row).transpose();
    nonnegative[c] = held[c].side != 0;
  }
  report.held_rows = static_cast<int>(held.size());
  const SignConstrainedLsq lsq = solveSignConstrainedLsq(G, -gradient, nonnegative);
  report.residual = lsq.residual;
  report.converged = lsq.converged;
  report.relative = report.residual / report.scale;
  report.pass = report.relative <= options.tolerance;
  return report;
}

double boundMagnitude(const Level& L, int i) {
  double m = 0.0;
  if (std::isfinite(L.lb[i])) m = std::max(m, std::abs(L.lb[i]));
  if (std::isfinite(L.ub[i])) m = std::max(m, std::abs(L.ub[i]));
  return m;
}

}  // namespace

std::vector<HeldRow> heldRows(const Problem& problem, const Eigen::Ref<const Eigen::VectorXd>& u, int last,
                              const KktOptions& options) {
  return heldRowsAt(problem, slacksAt(problem, u), last, u, options);
}

std::vector<Eigen::VectorXd> slacksAt(const Problem& problem, const Eigen::Ref<const Eigen::VectorXd>& u) {
  std::vector<Eigen::VectorXd> w(problem.levels.size());
  for (std::size_t k = 0; k < problem.levels.size(); ++k) {
    const Level& L = problem.levels[k];
    const Eigen::VectorXd v = L.A * u;
    w[k] = v - v.cwiseMax(L.lb).cwiseMin(L.ub);
  }
  return w;
}

KktReport checkKkt(const Problem& problem, const Eigen::Ref<const Eigen::VectorXd>& u_in, const KktOptions& options) {
  const Eigen::VectorXd u = u_in;
  const std::vector<Eigen::VectorXd> w = slacksAt(problem, u);
  KktReport report;
  const int p = static_cast<int>(problem.levels.size());
  auto record = [&](const KktLevelReport& level) {
    report.levels.push_back(level);
    if (level.relative > report.worst || report.worst_level < 0) { report.worst = level.relative; report.worst_level = level.level; }
    report.pass = report.pass && level.pass;
  };
  for (int k = 0; k < p; ++k) {
    const Eigen::VectorXd gradient = problem.levels[k].A.transpose() * w[k];  // of 1/2 ||w_k(u)||^2
    KktLevelReport level = certifyLevel(problem, w, k, gradient, 1.0 + gradient.norm(), u, options);
    level.violation = w[k].norm();
    record(level);
  }
  if (options.check_minimum_norm) record(certifyLevel(problem, w, p, u, 1.0 + u.norm(), u, options));
  return report;
}

std::string KktReport::summary() const {
  std::ostringstream os;
  os << (pass ? "KKT pass" : "KKT FAIL") << ", worst relative residual " << worst << " at level " << worst_level << "\n";
  for (const KktLevelReport& l : levels)
    os << "  level " << l.level << ": residual " << l.residual << " (relative " << l.relative << "), ||w|| "
       << l.violation << ", held rows above " << l.held_rows
       << (l.converged ? "" : " (multiplier search at its cap: the residual is an upper bound)")
       << (l.pass ? "" : "  <-- fails") << "\n";
  return os.str();
}

ViolationComparison compareViolations(const Problem& problem, const std::vector<Eigen::VectorXd>& a,
                                      const std::vector<Eigen::VectorXd>& b, double tolerance) {
  ViolationComparison c;
  const std::size_t p = problem.levels.size();
  if (a.size() != p || b.size() != p) {
    c.agree = false;
    c.message = "slack vectors have " + std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                " levels, expected " + std::to_string(p);
    return c;
  }
  for (std::size_t k = 0; k < p; ++k) {
    const Level& L = problem.levels[k];
    if (a[k].size() != L.rows() || b[k].size() != L.rows()) {
      c = ViolationComparison{false, static_cast<int>(k), -1, 0, 0, 0, "level " + std::to_string(k) + ": wrong slack size"};
      return c;
    }
    for (int i = 0; i < L.rows(); ++i) {
      const double allowed = tolerance * (1.0 + boundMagnitude(L, i));
      const double va = std::abs(a[k][i]), vb = std::abs(b[k][i]);
      if (!(std::abs(va - vb) <= allowed)) {  // also catches NaN
        std::ostringstream os;
        os << "level " << k << ", row " << i << ": violations " << va << " and " << vb << " differ by "
           << std::abs(va - vb) << " > " << allowed;
        return ViolationComparison{false, static_cast<int>(k), i, va, vb, allowed, os.str()};
      }
    }
  }
  return c;
}

ViolationComparison compareViolations(const Problem& problem, const Eigen::Ref<const Eigen::VectorXd>& u_first,
                                      const Eigen::Ref<const Eigen::VectorXd>& u_second, double tolerance) {
  return compareViolations(problem, slacksAt(problem, u_first), slacksAt(problem, u_second), tolerance);
}

}  // namespace hqp::test
