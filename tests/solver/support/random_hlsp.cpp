#include "random_hlsp.hpp"

#include <algorithm>
#include <cmath>

namespace hqp::test {

namespace {

double uniform(std::mt19937& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
int uniformInt(std::mt19937& rng, int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }
bool coin(std::mt19937& rng, double p) { return uniform(rng, 0.0, 1.0) < p; }

Eigen::MatrixXd randomMatrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols, double a = -1.0, double b = 1.0) {
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = uniform(rng, a, b);
  return M;
}

}  // namespace

Eigen::MatrixXd RandomHlspModel::Drifting::at(double t, double drift) const {
  if (drift == 0.0) return M0;
  return M0 + (drift * std::sin(t + phase)) * M1;
}

RandomHlspModel::RandomHlspModel(const RandomHlspOptions& options, std::mt19937& rng, double drift)
    : options_(options), drift_(drift) {
  const int n = options_.n;
  auto drifting = [&](Eigen::Index r, Eigen::Index c, double a = -1.0, double b = 1.0) {
    Drifting d{randomMatrix(rng, r, c, a, b), randomMatrix(rng, r, c), uniform(rng, 0.0, 6.283185307179586)};
    return d;
  };
  std::vector<RandomLevelSpec> specs = options_.levels;
  const bool with_bounds = options_.bounds_level_vars > 0 && !options_.equality_only;
  if (with_bounds) specs.insert(specs.begin(), RandomLevelSpec{std::min(options_.bounds_level_vars, n), 0, 0, 1.0});
  const int p = static_cast<int>(specs.size());
  u_ref_ = drifting(n, 1);
  rows_.resize(p);
  is_bounds_level_.assign(p, false);
  X_.resize(p); F_.resize(p); Y_.resize(p); G_.resize(p);
  bounds_.resize(p);
  noise_.resize(p);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int k = 0; k < p; ++k) {
    const RandomLevelSpec& s = specs[k];
    const int m = std::max(0, s.rows);
    rows_[k] = m;
    is_bounds_level_[k] = with_bounds && k == 0;
    bounds_[k].resize(m);
    noise_[k] = Eigen::VectorXd::Zero(m);
    if (is_bounds_level_[k]) {  // simple bounds -h <= u_j <= h (joint limits), fixed in time
      for (int i = 0; i < m; ++i) bounds_[k][i] = RowBounds{3, uniform(rng, 0.2, 1.0), 0.0};
      continue;
    }
    const int rf = std::min({s.rank_free < 0 ? m : s.rank_free, m, n});
    const int rl = k == 0 ? 0 : std::min(s.rank_linked, m);
    X_[k] = drifting(m, rf);
    F_[k] = drifting(rf, n);
    Y_[k] = drifting(m, rl);
    for (int j = 0; j < k; ++j) G_[k].push_back(drifting(rl, rows_[j]));
    const double ineq = options_.equality_only ? 0.0 : (s.inequality_fraction >= 0 ? s.inequality_fraction : options_.inequality_fraction);
    for (int i = 0; i < m; ++i) {
      noise_[k][i] = options_.conflict_noise * gauss(rng);
      RowBounds b;
      if (coin(rng, ineq)) {
        b.kind = coin(rng, options_.two_sided_fraction) ? 3 : (coin(rng, 0.5) ? 1 : 2);
        const double margin = uniform(rng, 0.05, 0.5);
        b.offset = coin(rng, options_.activity) ? -margin : margin;  // < 0: the bound cuts u_ref
        b.width = uniform(rng, 0.2, 1.0) * (coin(rng, 0.5) ? 1.0 : -1.0);  // sign: which side is the cut one
      }
      bounds_[k][i] = b;
    }
  }
}

Problem RandomHlspModel::problem(double t, const std::vector<std::vector<bool>>* present) const {
  const int n = options_.n;
  const int p = levelCount();
  const Eigen::VectorXd u_ref = u_ref_.at(t, drift_);
  std::vector<Eigen::MatrixXd> A(p);
  Problem problem;
  problem.name = "random";
  problem.n = n;
  for (int k = 0; k < p; ++k) {
    const int m = rows_[k];
    if (is_bounds_level_[k]) {
      A[k] = Eigen::MatrixXd::Identity(m, n);
    } else {
      A[k] = X_[k].at(t, drift_) * F_[k].at(t, drift_);
      if (Y_[k].M0.cols() > 0) {
        Eigen::MatrixXd combination = Eigen::MatrixXd::Zero(Y_[k].M0.cols(), n);
        for (int j = 0; j < k; ++j) combination += G_[k][j].at(t, drift_) * A[j];
        A[k] += Y_[k].at(t, drift_) * combination;
      }
      if (options_.normalize_rows)
        for (int i = 0; i < m; ++i) {
          const double norm = A[k].row(i).norm();
          if (norm > 1e-12) A[k].row(i) /= norm;
        }
    }
    Level level(is_bounds_level_[k] ? "bounds" : "level" + std::to_string(k), n);
    for (int i = 0; i < m; ++i) {
      if (present && !(*present)[k][i]) continue;
      const RowBounds& b = bounds_[k][i];
      const double v = A[k].row(i).dot(u_ref) + noise_[k][i];
      double lo = v, hi = v;
      if (is_bounds_level_[k]) { lo = -b.offset; hi = b.offset; }
      else if (b.kind == 1) { lo = -kInf; hi = v + b.offset; }
      else if (b.kind == 2) { lo = v - b.offset; hi = kInf; }
      else if (b.kind == 3) {
        if (b.width > 0) { hi = v + b.offset; lo = hi - b.width; }
        else { lo = v - b.offset; hi = lo - b.width; }
      }
      level.addRow(A[k].row(i), lo, hi, present ? std::optional<std::int64_t>(1000 * k + i) : std::nullopt);
    }
    problem.levels.push_back(std::move(level));
  }
  return problem;
}

Problem randomHlsp(const RandomHlspOptions& options, std::mt19937& rng) { return RandomHlspModel(options, rng).problem(); }

Problem randomHlsp(const RandomHlspOptions& options, std::uint32_t seed) {
  std::mt19937 rng(seed);
  return randomHlsp(options, rng);
}

RandomHlspOptions randomLayout(std::mt19937& rng, int n_min, int n_max, bool equality_only, int max_levels) {
  RandomHlspOptions o;
  o.n = uniformInt(rng, n_min, n_max);
  o.equality_only = equality_only;
  const int p = uniformInt(rng, 1, std::max(1, std::min(max_levels, 1 + o.n / 4)));
  const int mean_rows = std::max(2, static_cast<int>(std::lround(0.7 * o.n / p)));
  for (int k = 0; k < p; ++k) {
    RandomLevelSpec s;
    s.rows = uniformInt(rng, 1, mean_rows);
    if (coin(rng, 0.3)) {  // full rank, possibly linked
      s.rank_free = s.rows;
      s.rank_linked = uniformInt(rng, 0, s.rows);
    } else {  // rank deficient
      s.rank_free = uniformInt(rng, 0, (s.rows + 1) / 2);
      s.rank_linked = uniformInt(rng, 0, s.rows);
    }
    if (k == 0) { s.rank_linked = 0; s.rank_free = std::max(1, s.rank_free); }
    if (s.rank_free == 0) s.rank_linked = std::max(1, s.rank_linked);
    o.levels.push_back(s);
  }
  return o;
}

std::vector<Problem> randomTrajectory(const RandomTrajectoryOptions& options, std::mt19937& rng) {
  RandomHlspModel model(options.problem, rng, options.drift);
  std::vector<std::vector<bool>> present(model.levelCount());
  for (int k = 0; k < model.levelCount(); ++k) present[k].assign(model.levelRows(k), true);
  const bool toggling = options.toggle_probability > 0.0;
  std::vector<Problem> steps;
  steps.reserve(options.steps);
  for (int s = 0; s < options.steps; ++s) {
    if (toggling && s > 0)
      for (int k = 0; k < model.levelCount(); ++k)
        for (int i = 0; i < model.levelRows(k); ++i)
          if (model.rowIsInequality(k, i) && !(options.problem.bounds_level_vars > 0 && k == 0) &&
              coin(rng, options.toggle_probability))
            present[k][i] = !present[k][i];
    Problem problem = model.problem(s * options.dt, toggling ? &present : nullptr);
    problem.name = "random-t" + std::to_string(s);
    steps.push_back(std::move(problem));
  }
  return steps;
}

std::vector<Problem> randomTrajectory(const RandomTrajectoryOptions& options, std::uint32_t seed) {
  std::mt19937 rng(seed);
  return randomTrajectory(options, rng);
}

}  // namespace hqp::test
