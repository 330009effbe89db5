#include "cases.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace hqp::bench {

namespace {

constexpr double kTwoPi = 6.283185307179586;

Eigen::MatrixXd gaussian(int rows, int cols, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> g(0.0, scale);
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = g(rng);
  return M;
}

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Level equalityLevel(const std::string& name, const Eigen::MatrixXd& A, const Eigen::VectorXd& e) {
  Level L;
  L.name = name;
  L.A = A;
  L.lb = e;
  L.ub = e;
  return L;
}

Level randomEqualityLevel(const std::string& name, int rows, int n, std::mt19937& rng) {
  return equalityLevel(name, gaussian(rows, n, rng), gaussian(rows, 1, rng));
}

/// M(s) = M0 + amp * (sin(2 pi f s + phi) M1 + cos(2 pi f s + phi) M2): smooth in s.
struct Drifting {
  Eigen::MatrixXd M0, M1, M2;
  double f = 1, phi = 0, amp = 0;
  Drifting() = default;
  Drifting(int rows, int cols, std::mt19937& rng, double scale, double amplitude, double freq)
      : M0(gaussian(rows, cols, rng, scale)), M1(gaussian(rows, cols, rng, scale)),
        M2(gaussian(rows, cols, rng, scale)), f(freq), phi(uniform(rng, 0, kTwoPi)), amp(amplitude) {}
  Eigen::MatrixXd at(double s) const {
    const double a = kTwoPi * f * s + phi;
    return M0 + amp * (std::sin(a) * M1 + std::cos(a) * M2);
  }
};

/// Embeds the columns `cols` of a dense block into a rows x n matrix.
Eigen::MatrixXd embed(const Eigen::MatrixXd& block, const std::vector<int>& cols, int n) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(block.rows(), n);
  for (std::size_t c = 0; c < cols.size(); ++c) A.col(cols[c]) = block.col(static_cast<int>(c));
  return A;
}

std::vector<int> range(int first, int last_exclusive) {
  std::vector<int> v;
  for (int i = first; i < last_exclusive; ++i) v.push_back(i);
  return v;
}

std::vector<int> concat(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

Problem paperStack36(std::uint32_t seed) {
  std::mt19937 rng(seed);
  Problem p;
  p.name = "paper-36x6";
  p.n = 36;
  for (int k = 0; k < 6; ++k) p.levels.push_back(randomEqualityLevel("eq" + std::to_string(k + 1), 6, 36, rng));
  return p;
}

Problem paperStack50(std::uint32_t seed) {
  std::mt19937 rng(seed);
  Problem p;
  p.name = "paper-50";
  p.n = 50;
  const int rows[] = {3, 6, 6, 12, 50};
  for (int k = 0; k < 5; ++k)
    p.levels.push_back(randomEqualityLevel("eq" + std::to_string(k + 1), rows[k], 50, rng));
  return p;
}

// Humanoid layout (36 variables): 0-5 floating base (unbounded), 6-11 left leg,
// 12-17 right leg, 18-20 torso, 21-27 left arm, 28-35 right arm + head.
// Joint j has normalised limits [-1, 1] and position q_j(s) (prescribed,
// smooth); its velocity bound is the box
//   max(-vmax, g (-1 - q_j)) <= u_j <= min(vmax, g (1 - q_j)),
// around zero, tightening on one side as the joint approaches a limit. A few
// joints stay close to a limit for the whole trajectory and four are slow
// (a small velocity limit on both sides).
std::vector<Problem> humanoidTrajectory(const HumanoidOptions& o) {
  std::mt19937 rng(o.seed);
  const int n = 36;
  const std::vector<int> base = range(0, 6), lleg = range(6, 12), torso = range(18, 21),
                         rarm = range(28, 36);
  const std::vector<int> foot_cols = concat(base, lleg);
  const std::vector<int> hand_cols = concat(concat(base, torso), rarm);

  // Jacobians: dense random blocks drifting smoothly along the trajectory.
  Drifting J_com(3, n, rng, 1.0 / std::sqrt(n), 0.25, 1.0);
  Drifting J_foot(6, static_cast<int>(foot_cols.size()), rng, 1.0 / std::sqrt(12.0), 0.25, 1.0);
  Drifting J_hand(6, static_cast<int>(hand_cols.size()), rng, 1.0 / std::sqrt(17.0), 0.25, 1.5);
  const std::vector<int> coll_cols = concat(concat(base, torso), concat(range(21, 28), rarm));
  Drifting J_coll(o.collision_rows, static_cast<int>(coll_cols.size()), rng,
                  1.0 / std::sqrt(static_cast<double>(coll_cols.size())), 0.3, 1.0);

  // Targets.
  Drifting e_com(3, 1, rng, 0.05, 1.0, 2.0);
  Drifting e_foot(6, 1, rng, 0.01, 1.0, 3.0);
  Drifting e_hand_dir(6, 1, rng, 1.0, 0.8, 1.0);
  const double hand_phase = uniform(rng, 0, kTwoPi);

  // Joint positions: most joints swing well inside their limits; 8 stay close
  // to one limit (tight side of the velocity box), at alternating ends.
  const int nj = 30;
  std::vector<double> qc(nj), qa(nj), qf(nj), qphi(nj);
  // Joint indices (variable = 6 + index): left leg (feet task), torso and right
  // arm (hand task), one joint of the right leg (CoM only).
  const std::vector<int> tight = {1, 4, 8, 13, 22, 24, 26, 28};
  for (int j = 0; j < nj; ++j) {
    qc[j] = uniform(rng, -0.3, 0.3);
    qa[j] = uniform(rng, 0.1, 0.5);
    qf[j] = static_cast<double>(1 + (j % 3));
    qphi[j] = uniform(rng, 0, kTwoPi);
  }
  for (std::size_t t = 0; t < tight.size(); ++t) {
    const int j = tight[t];
    qc[j] = (t % 2 == 0 ? 1.0 : -1.0) * uniform(rng, 0.95, 0.98);
    qa[j] = uniform(rng, 0.01, 0.03);
  }
  // Four slow joints: a small velocity limit on both sides.
  std::vector<double> vmax(nj, 1.0);
  for (int j : {2, 14, 25, 29}) vmax[j] = uniform(rng, 0.02, 0.05);
  const double gain = 2.0;

  // Collision rows J_d u >= b, b = -g_d (d - d_safe): 8 pairs close to contact
  // (b near 0, may become positive: push away), the others far (b << 0).
  std::vector<double> dc(o.collision_rows), da(o.collision_rows), df(o.collision_rows), dphi(o.collision_rows);
  for (int i = 0; i < o.collision_rows; ++i) {
    const bool close = i % 5 < 2;  // 8 of 20
    dc[i] = close ? uniform(rng, -0.01, 0.03) : uniform(rng, 0.4, 1.0);
    da[i] = close ? uniform(rng, 0.01, 0.04) : uniform(rng, 0.05, 0.2);
    df[i] = static_cast<double>(1 + (i % 2));
    dphi[i] = uniform(rng, 0, kTwoPi);
  }
  const double coll_gain = 2.0;

  std::vector<Problem> traj;
  traj.reserve(o.steps);
  for (int step = 0; step < o.steps; ++step) {
    const double s = static_cast<double>(step) / o.steps;
    Problem p;
    p.n = n;
    char name[64];
    std::snprintf(name, sizeof name, "%s-t%04d", o.collision_rows > 0 ? "collision" : "humanoid", step);
    p.name = name;

    Level bounds;
    bounds.name = "joint-limits";
    bounds.A = Eigen::MatrixXd::Zero(nj, n);
    bounds.lb.resize(nj);
    bounds.ub.resize(nj);
    for (int j = 0; j < nj; ++j) {
      const double q = std::clamp(qc[j] + qa[j] * std::sin(kTwoPi * qf[j] * s + qphi[j]), -0.999, 0.999);
      bounds.A(j, 6 + j) = 1.0;
      bounds.lb[j] = std::max(-vmax[j], gain * (-1.0 - q));
      bounds.ub[j] = std::min(vmax[j], gain * (1.0 - q));
    }
    p.levels.push_back(bounds);

    if (o.collision_rows > 0) {
      Level coll;
      coll.name = "collision";
      coll.A = embed(J_coll.at(s), coll_cols, n);
      for (int i = 0; i < coll.A.rows(); ++i) coll.A.row(i).normalize();
      coll.lb.resize(o.collision_rows);
      coll.ub = Eigen::VectorXd::Constant(o.collision_rows, kInf);
      for (int i = 0; i < o.collision_rows; ++i) {
        const double d = dc[i] + da[i] * std::sin(kTwoPi * df[i] * s + dphi[i]);
        coll.lb[i] = -coll_gain * (d - 0.01);
      }
      p.levels.push_back(coll);
    }

    p.levels.push_back(equalityLevel("com", J_com.at(s), e_com.at(s)));
    p.levels.push_back(equalityLevel("feet", embed(J_foot.at(s), foot_cols, n), e_foot.at(s)));
    // Hand: the target error grows to out-of-reach magnitudes twice per trajectory.
    const double m = 0.3 + 1.5 * std::pow(std::max(0.0, std::sin(kTwoPi * 2.0 * s + hand_phase)), 2);
    Eigen::VectorXd dir = e_hand_dir.at(s);
    dir.normalize();
    p.levels.push_back(equalityLevel("hand", embed(J_hand.at(s), hand_cols, n), m * dir));
    p.levels.push_back(equalityLevel("velocity", Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Zero(n)));
    traj.push_back(std::move(p));
  }
  return traj;
}

Problem scalingProblem(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  Problem p;
  p.n = n;
  p.name = "scale-" + std::to_string(n);

  Level bounds;
  bounds.name = "bounds";
  bounds.A = Eigen::MatrixXd::Identity(n, n);
  bounds.lb.resize(n);
  bounds.ub.resize(n);
  for (int j = 0; j < n; ++j) {
    bounds.lb[j] = -uniform(rng, 0.3, 1.0);
    bounds.ub[j] = uniform(rng, 0.3, 1.0);
    if (j % 10 == 3) bounds.ub[j] = uniform(rng, 0.0, 0.05);   // near the upper limit
    if (j % 10 == 7) bounds.lb[j] = -uniform(rng, 0.0, 0.05);  // near the lower limit
  }
  p.levels.push_back(bounds);

  Level ineq;
  ineq.name = "inequalities";
  const int m = n / 2;
  ineq.A = gaussian(m, n, rng, 1.0 / std::sqrt(static_cast<double>(n)));
  ineq.lb = Eigen::VectorXd::Constant(m, -kInf);
  ineq.ub = Eigen::VectorXd::Constant(m, kInf);
  for (int i = 0; i < m; ++i) {
    const double b = uniform(rng, -0.02, 0.4);
    if (i % 2 == 0) ineq.ub[i] = b;   // a u <= b
    else ineq.lb[i] = -b;             // a u >= -b
  }
  p.levels.push_back(ineq);

  p.levels.push_back(equalityLevel("task1", gaussian(6, n, rng, 1.0 / std::sqrt(6.0)), gaussian(6, 1, rng, 0.5)));
  p.levels.push_back(equalityLevel("task2", gaussian(6, n, rng, 1.0 / std::sqrt(6.0)), gaussian(6, 1, rng, 0.5)));
  p.levels.push_back(equalityLevel("posture", gaussian(n, n, rng, 1.0 / std::sqrt(static_cast<double>(n))),
                                   gaussian(n, 1, rng, 0.2)));
  return p;
}

std::vector<BenchCase> builtinCases(int trajectory_steps) {
  std::vector<BenchCase> cases;
  cases.push_back({"paper-36x6", "36 vars, 6 equality levels x 6 dense rows", {paperStack36(36)}, false});
  cases.push_back({"paper-50", "50 vars, equality levels 3/6/6/12/50 (last conflicts)", {paperStack50(50)}, false});
  HumanoidOptions h;
  h.steps = trajectory_steps;
  h.seed = 7;
  cases.push_back({"humanoid", "36 vars: 30 joint bounds | CoM 3 | feet 6 | hand 6 | velocity 36; " +
                                   std::to_string(h.steps) + "-step trajectory",
                   humanoidTrajectory(h), true});
  h.collision_rows = 20;
  h.seed = 8;
  cases.push_back({"collision", "humanoid + 20 one-sided collision rows at level 2; " +
                                    std::to_string(h.steps) + "-step trajectory",
                   humanoidTrajectory(h), true});
  for (int n : {20, 50, 100, 200})
    cases.push_back({"scale-" + std::to_string(n),
                     std::to_string(n) + " vars: " + std::to_string(n) + " bounds | " + std::to_string(n / 2) +
                         " one-sided | eq 6 | eq 6 | eq " + std::to_string(n),
                     {scalingProblem(n, 1000u + static_cast<std::uint32_t>(n))}, false});
  return cases;
}

}  // namespace hqp::bench
