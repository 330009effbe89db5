#include "lsi_active_set.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

namespace hqp::baselines {

namespace {

constexpr double kTieTolerance = 1e-12;  // step lengths closer than this are ties
constexpr int kDegenerateStepsBeforeBland = 3;

bool isActive(RowState s) { return s != RowState::Inactive; }

/// Pseudo-inverse of the active hard rows and an orthonormal basis of their kernel.
struct HardFactor {
  Eigen::MatrixXd pinv;  ///< n x rows
  Eigen::MatrixXd Z;     ///< n x (n - rank)
};

HardFactor factorHardRows(const Eigen::MatrixXd& Cw, Eigen::Index n, double rank_threshold) {
  HardFactor f;
  if (Cw.rows() == 0) {
    f.pinv.setZero(n, 0);
    f.Z.setIdentity(n, n);
    return f;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Cw, Eigen::ComputeThinU | Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double threshold = rank_threshold * std::max(1.0, s[0]);
  Eigen::Index rank = 0;
  while (rank < s.size() && s[rank] > threshold) ++rank;
  f.pinv = svd.matrixV().leftCols(rank) * s.head(rank).cwiseInverse().asDiagonal() *
           svd.matrixU().leftCols(rank).transpose();
  f.Z = svd.matrixV().rightCols(n - rank);
  return f;
}

/// Minimum-norm least-squares solution M^+ b, singular values <= threshold dropped.
Eigen::VectorXd pinvSolve(const Eigen::MatrixXd& M, const Eigen::VectorXd& b, double threshold) {
  if (M.rows() == 0 || M.cols() == 0) return Eigen::VectorXd::Zero(M.cols());
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::VectorXd c = svd.matrixU().transpose() * b;
  for (Eigen::Index i = 0; i < s.size(); ++i) c[i] = s[i] > threshold ? c[i] / s[i] : 0.0;
  return svd.matrixV() * c;
}

double maxRowNorm(const Eigen::Ref<const Eigen::MatrixXd>& M) {
  return M.rows() == 0 ? 0.0 : M.rowwise().norm().maxCoeff();
}

/// The first row met along a step (ratio test). Global index: hard rows first, then objective rows.
struct Blocking {
  double t = 1.0;
  int index = -1;
  RowState side = RowState::Inactive;
  double rate = 0.0;  ///< |d(row value)/dt| / ||row||, prefers well-conditioned rows among ties
};

}  // namespace

LsiOutcome solveLsi(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& lb,
                    const Eigen::Ref<const Eigen::VectorXd>& ub, const Eigen::Ref<const Eigen::MatrixXd>& C,
                    const Eigen::Ref<const Eigen::VectorXd>& lo, const Eigen::Ref<const Eigen::VectorXd>& hi,
                    const LsiSettings& settings, int max_iterations, Eigen::Ref<Eigen::VectorXd> u) {
  const Eigen::Index n = u.size(), mA = A.rows(), mC = C.rows();
  LsiOutcome out;
  std::vector<RowState>& obj = out.objective_state;
  std::vector<RowState>& hard = out.hard_state;
  obj.assign(mA, RowState::Inactive);
  hard.assign(mC, RowState::Inactive);

  // Initial point (eq. 45): slack = violation at u; violated rows start active on their side.
  Eigen::VectorXd w = Eigen::VectorXd::Zero(mA);
  for (Eigen::Index i = 0; i < mA; ++i) {
    const double v = A.row(i).dot(u);
    if (lb[i] == ub[i]) { obj[i] = RowState::Equality; w[i] = v - lb[i]; }
    else if (v > ub[i]) { obj[i] = RowState::Upper; w[i] = v - ub[i]; }
    else if (v < lb[i]) { obj[i] = RowState::Lower; w[i] = v - lb[i]; }
  }
  for (Eigen::Index j = 0; j < mC; ++j)
    if (lo[j] == hi[j]) hard[j] = RowState::Equality;

  auto boundOf = [](RowState s, double l, double h) { return s == RowState::Upper ? h : l; };
  auto tol = [&](double bound) { return settings.feasibility_tolerance * (1.0 + std::abs(bound)); };
  const double objective_scale = std::max(1.0, maxRowNorm(A));
  const double u_scale_floor = 1e-14;
  int degenerate_steps = 0;

  while (out.iterations < max_iterations) {
    ++out.iterations;
    const bool bland = degenerate_steps >= kDegenerateStepsBeforeBland;

    // Working set: active hard rows (Cw u = dw) and active objective rows (Aa u - ba = w_a).
    std::vector<Eigen::Index> hw, aw;
    for (Eigen::Index j = 0; j < mC; ++j) if (isActive(hard[j])) hw.push_back(j);
    for (Eigen::Index i = 0; i < mA; ++i) if (isActive(obj[i])) aw.push_back(i);
    Eigen::MatrixXd Cw(hw.size(), n), Aa(aw.size(), n);
    Eigen::VectorXd dw(hw.size()), ba(aw.size());
    for (std::size_t r = 0; r < hw.size(); ++r) { Cw.row(r) = C.row(hw[r]); dw[r] = boundOf(hard[hw[r]], lo[hw[r]], hi[hw[r]]); }
    for (std::size_t r = 0; r < aw.size(); ++r) { Aa.row(r) = A.row(aw[r]); ba[r] = boundOf(obj[aw[r]], lb[aw[r]], ub[aw[r]]); }

    // EQP of the working set (eq. 40-43), minimum-norm step:
    // restore Cw u = dw, then least squares of the objective rows in the kernel Z of Cw (eq. 26-30).
    const HardFactor F = factorHardRows(Cw, n, settings.rank_threshold);
    const Eigen::VectorXd uc = u + F.pinv * (dw - Cw * u);
    const Eigen::VectorXd y = pinvSolve(Aa * F.Z, ba - Aa * uc, settings.rank_threshold * objective_scale);
    const Eigen::VectorXd p = uc + F.Z * y - u;
    Eigen::VectorXd q = -w;  // inactive rows: slack -> 0
    for (std::size_t r = 0; r < aw.size(); ++r) q[aw[r]] = A.row(aw[r]).dot(u + p) - ba[r] - w[aw[r]];
    if (!p.allFinite() || !q.allFinite()) return out;  // caller reports the non-finite u

    // Ratio test on the inactive rows: value s(t) = s + t ds must stay within its bounds.
    Blocking block;
    auto consider = [&](int index, double s, double ds, double l, double h, double row_norm) {
      RowState side = RowState::Inactive;
      double ti = 0.0;
      if (ds > 0 && h < std::numeric_limits<double>::infinity() && s + ds > h + tol(h)) {
        side = RowState::Upper; ti = std::max(0.0, (h - s) / ds);
      } else if (ds < 0 && l > -std::numeric_limits<double>::infinity() && s + ds < l - tol(l)) {
        side = RowState::Lower; ti = std::max(0.0, (l - s) / ds);
      }
      if (side == RowState::Inactive) return;
      const double rate = std::abs(ds) / std::max(row_norm, 1e-300);
      const bool tie = std::abs(ti - block.t) <= kTieTolerance;
      const bool better = ti < block.t - kTieTolerance ||
                          (tie && block.index >= 0 && (bland ? index < block.index : rate > block.rate)) ||
                          (tie && block.index < 0);
      if (better) block = Blocking{ti, index, side, rate};
    };
    for (Eigen::Index j = 0; j < mC; ++j)
      if (!isActive(hard[j])) consider(static_cast<int>(j), C.row(j).dot(u), C.row(j).dot(p), lo[j], hi[j], C.row(j).norm());
    for (Eigen::Index i = 0; i < mA; ++i)
      if (!isActive(obj[i]))
        consider(static_cast<int>(mC + i), A.row(i).dot(u) - w[i], A.row(i).dot(p) - q[i], lb[i], ub[i], A.row(i).norm());

    u += block.t * p;
    w += block.t * q;
    const bool moved = block.t * (p.norm() + q.norm()) > u_scale_floor * (1.0 + u.norm());
    degenerate_steps = moved ? 0 : degenerate_steps + 1;
    if (block.index >= 0) {  // a row blocks: activate it on the side it hits
      if (block.index < mC) hard[block.index] = block.side;
      else obj[block.index - mC] = block.side;
      continue;
    }

    // Full step: the iterate is the EQP optimum; check the multipliers' signs.
    // Objective rows: lambda = w (eq. 38). Hard rows: Cw^T lambda = -Aa^T w_a (eq. 39).
    Eigen::VectorXd wa(aw.size());
    for (std::size_t r = 0; r < aw.size(); ++r) wa[r] = w[aw[r]];
    const Eigen::VectorXd lambda = -F.pinv.transpose() * (Aa.transpose() * wa);
    const double mtol = settings.multiplier_tolerance * (1.0 + (w.size() ? w.lpNorm<Eigen::Infinity>() : 0.0));
    int drop = -1;
    double worst = 0.0;
    auto check = [&](int index, RowState side, double multiplier) {
      const double wrong = side == RowState::Upper ? -multiplier : (side == RowState::Lower ? multiplier : 0.0);
      if (wrong <= mtol) return;
      if (drop < 0 || (bland ? index < drop : wrong > worst)) { drop = index; worst = wrong; }
    };
    for (std::size_t r = 0; r < hw.size(); ++r) check(static_cast<int>(hw[r]), hard[hw[r]], lambda[r]);
    for (std::size_t r = 0; r < aw.size(); ++r) check(static_cast<int>(mC + aw[r]), obj[aw[r]], wa[r]);
    if (drop < 0) {
      out.converged = true;
      return out;
    }
    if (drop < mC) hard[drop] = RowState::Inactive;
    else obj[drop - mC] = RowState::Inactive;
  }
  return out;
}

}  // namespace hqp::baselines
