#include "brute_force.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "kkt_certificate.hpp"

namespace hqp::test {

namespace {

struct Row {
  Eigen::RowVectorXd a;
  double lo, hi;
};

/// Choices of one row in the enumeration: 0 inactive, 1 at lo, 2 at hi (equalities: always at lo).
std::vector<int> choicesOf(const Row& r) {
  if (r.lo == r.hi) return {1};
  std::vector<int> c{0};
  if (std::isfinite(r.lo)) c.push_back(1);
  if (std::isfinite(r.hi)) c.push_back(2);
  return c;
}

Eigen::VectorXd pinvSolve(const Eigen::MatrixXd& M, const Eigen::VectorXd& b, double threshold) {
  if (M.rows() == 0 || M.cols() == 0) return Eigen::VectorXd::Zero(M.cols());
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double t = threshold * std::max(1.0, s[0]);
  Eigen::VectorXd c = svd.matrixU().transpose() * b;
  for (Eigen::Index i = 0; i < s.size(); ++i) c[i] = s[i] > t ? c[i] / s[i] : 0.0;
  return svd.matrixV() * c;
}

/// Minimum-norm solution of min ||A x - b|| s.t. C x = d (least squares on C if inconsistent).
Eigen::VectorXd solveLse(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::MatrixXd& C,
                         const Eigen::VectorXd& d, int n, double threshold) {
  Eigen::VectorXd xc = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd Z = Eigen::MatrixXd::Identity(n, n);
  if (C.rows() > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeThinU | Eigen::ComputeFullV);
    const Eigen::VectorXd& s = svd.singularValues();
    const double t = threshold * std::max(1.0, s[0]);
    Eigen::Index r = 0;
    while (r < s.size() && s[r] > t) ++r;
    xc = svd.matrixV().leftCols(r) * (s.head(r).cwiseInverse().asDiagonal() * (svd.matrixU().leftCols(r).transpose() * d));
    Z = svd.matrixV().rightCols(n - r);
  }
  if (A.rows() == 0 || Z.cols() == 0) return xc;
  return xc + Z * pinvSolve(A * Z, b - A * xc, threshold);
}

double violationSquared(const std::vector<Row>& rows, const Eigen::VectorXd& x) {
  double f = 0;
  for (const Row& r : rows) {
    const double v = r.a.dot(x);
    const double w = v - std::min(std::max(v, r.lo), r.hi);
    f += w * w;
  }
  return f;
}

}  // namespace

BruteForceResult bruteForceSolve(const Problem& problem, const BruteForceOptions& options) {
  BruteForceResult result;
  if (auto error = validate(problem)) { result.message = error->message; return result; }
  const int n = problem.n, p = static_cast<int>(problem.levels.size());
  std::vector<Row> hard;  // higher levels, frozen (eq. 36)
  Eigen::VectorXd best_x = Eigen::VectorXd::Zero(n);
  for (int k = 0; k <= p; ++k) {
    std::vector<Row> objective;
    if (k < p) {
      const Level& L = problem.levels[k];
      for (int i = 0; i < L.rows(); ++i) objective.push_back({L.A.row(i), L.lb[i], L.ub[i]});
    } else {
      for (int j = 0; j < n; ++j) objective.push_back({Eigen::RowVectorXd::Unit(n, j), 0.0, 0.0});
    }
    if (objective.empty()) { result.optimum.push_back(0.0); continue; }
    // The enumeration: one mixed-radix digit per row, hard rows first.
    std::vector<const Row*> rows;
    std::vector<std::vector<int>> choices;
    long total = 1;
    for (const Row& r : hard) { rows.push_back(&r); choices.push_back(choicesOf(r)); }
    for (const Row& r : objective) { rows.push_back(&r); choices.push_back(choicesOf(r)); }
    for (const auto& c : choices) {
      total *= static_cast<long>(c.size());
      if (total > options.max_candidates) {
        result.message = "level " + std::to_string(k) + ": more than " + std::to_string(options.max_candidates) + " active sets";
        return result;
      }
    }
    const std::size_t nh = hard.size();
    double best = std::numeric_limits<double>::infinity();
    bool found = false;
    std::vector<std::size_t> digit(rows.size(), 0);
    for (long c = 0; c < total; ++c) {
      Eigen::MatrixXd C(0, n), A(0, n);
      Eigen::VectorXd d(0), b(0);
      auto append = [&](Eigen::MatrixXd& M, Eigen::VectorXd& v, const Row& r, double value) {
        M.conservativeResize(M.rows() + 1, n); M.bottomRows(1) = r.a;
        v.conservativeResize(v.size() + 1); v[v.size() - 1] = value;
      };
      for (std::size_t r = 0; r < rows.size(); ++r) {
        const int choice = choices[r][digit[r]];
        if (choice == 0) continue;
        const double value = choice == 1 ? rows[r]->lo : rows[r]->hi;
        if (r < nh) append(C, d, *rows[r], value); else append(A, b, *rows[r], value);
      }
      const Eigen::VectorXd x = solveLse(A, b, C, d, n, options.rank_threshold);
      ++result.candidates;
      bool feasible = x.allFinite();
      for (std::size_t r = 0; r < nh && feasible; ++r) {
        const double v = hard[r].a.dot(x);
        feasible = v >= hard[r].lo - options.feasibility_tolerance * (1.0 + std::abs(hard[r].lo)) &&
                   v <= hard[r].hi + options.feasibility_tolerance * (1.0 + std::abs(hard[r].hi));
      }
      if (feasible) {
        const double f = violationSquared(objective, x);
        if (f < best) { best = f; best_x = x; found = true; }
      }
      for (std::size_t r = 0; r < rows.size(); ++r) {  // next combination
        if (++digit[r] < choices[r].size()) break;
        digit[r] = 0;
      }
    }
    if (!found) { result.message = "level " + std::to_string(k) + ": no feasible candidate"; return result; }
    result.optimum.push_back(best);
    if (k == p) break;
    for (const Row& r : objective) {  // freeze level k at its optimal slack (eq. 36)
      const double v = r.a.dot(best_x);
      const double w = v - std::min(std::max(v, r.lo), r.hi);
      Row frozen{r.a, r.lo + w, r.hi + w};
      if (w > options.feasibility_tolerance * (1.0 + std::abs(r.hi))) frozen.lo = frozen.hi;
      else if (w < -options.feasibility_tolerance * (1.0 + std::abs(r.lo))) frozen.hi = frozen.lo;
      hard.push_back(frozen);
    }
  }
  result.u = best_x;
  result.w = slacksAt(problem, best_x);
  result.ok = true;
  return result;
}

}  // namespace hqp::test
