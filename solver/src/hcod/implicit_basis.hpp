// Kernels of the implicit-basis replay (implicit_replay*.cpp): Y = P H_0 H_1 ...
// kept as a permutation and reflections (Workspace::ib_*).
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Householder>

#include "workspace.hpp"

namespace hqp::detail::implicit_basis {

inline bool addsRank(double rho, double row_norm, double threshold) {
  return rho > threshold * std::max(1.0, row_norm);
}

/// x <- H_p x (x in coordinates, n entries).
inline void reflect(const Workspace& ws, int p, double* x) {
  const int len = ws.n - p - 1;
  const double tau = ws.ib_tau[p];
  if (tau == 0.0) return;
  Eigen::Map<Eigen::VectorXd> xt(x + p + 1, len);
  const auto v = ws.ib_V.col(p).segment(p + 1, len);
  const double s = tau * (x[p] + xt.dot(v));
  x[p] -= s;
  xt.noalias() -= s * v;
}

constexpr int kLanes = kEqLanes;  // one packet width for all the solver's kernels
using Packet = Eigen::Matrix<double, kLanes, 1>;

/// The packet's rows (columns of P, kLanes wide) times H_p: s = x v, x -= tau s v^T.
inline void reflectPacket(const Workspace& ws, int p, double* P) {
  const double tau = ws.ib_tau[p];
  if (tau == 0.0) return;
  const int n = ws.n;
  const double* v = ws.ib_V.col(p).data();
  Packet s = Eigen::Map<const Packet>(P + p * kLanes);
  // Four chains: one would wait for each multiply-add's latency (measured:
  // 3-10 % of a time-warm humanoid or collision step, old and new code
  // alternated pass by pass in one binary).
  Packet s1 = Packet::Zero(), s2 = Packet::Zero(), s3 = Packet::Zero();
  int i = p + 1;
  for (; i + 3 < n; i += 4) {
    s += v[i] * Eigen::Map<const Packet>(P + i * kLanes);
    s1 += v[i + 1] * Eigen::Map<const Packet>(P + (i + 1) * kLanes);
    s2 += v[i + 2] * Eigen::Map<const Packet>(P + (i + 2) * kLanes);
    s3 += v[i + 3] * Eigen::Map<const Packet>(P + (i + 3) * kLanes);
  }
  for (; i < n; ++i) s += v[i] * Eigen::Map<const Packet>(P + i * kLanes);
  s += (s1 + s2) + s3;
  s *= tau;
  Eigen::Map<Packet>(P + p * kLanes) -= s;
  for (int j = p + 1; j < n; ++j) Eigen::Map<Packet>(P + j * kLanes) -= v[j] * s;
}

/// While Y is a permutation: variable var's column moves to column `to` (the
/// variable there takes var's old column).
inline void moveVariableColumn(Workspace& ws, int var, int to) {
  const int from = ws.ib_col_of_var[var];
  const int v_here = ws.ib_var_of_col[to];
  ws.ib_var_of_col[to] = var;
  ws.ib_var_of_col[from] = v_here;
  ws.ib_col_of_var[var] = to;
  ws.ib_col_of_var[v_here] = from;
}

/// The reflection of pivot `piv` for lane q of the packet P, whose entries
/// from piv on are in `rest` (n - piv, overwritten): H_piv maps them to
/// (beta, 0, ...). It is applied to the packet's other lanes (lane q is zeroed
/// first, so that it is left alone), then lane q gets beta.
inline void reflectLaneToPivot(Workspace& ws, double* P, int q, int piv, Eigen::Ref<Eigen::VectorXd> rest) {
  const int n = ws.n, len = n - piv;
  auto essential = ws.ib_V.col(piv).segment(piv + 1, len - 1);
  double tau = 0, beta = 0;
  rest.makeHouseholder(essential, tau, beta);
  ws.ib_tau[piv] = tau;
  for (int j = piv; j < n; ++j) P[j * kLanes + q] = 0.0;
  reflectPacket(ws, piv, P);
  P[piv * kLanes + q] = beta;
}

/// out = Y^T a with the reflections of pivots [0, np); a in variable order.
inline void toCoordinates(const Workspace& ws, int np, const double* a, double* out) {
  for (int c = 0; c < ws.n; ++c) out[c] = a[ws.ib_var_of_col[c]];
  for (int p = 0; p < np; ++p) reflect(ws, p, out);
}

/// u = Y y (y is overwritten).
inline void fromCoordinates(const Workspace& ws, int np, double* y, Eigen::VectorXd& u) {
  for (int p = np - 1; p >= 0; --p) reflect(ws, p, y);
  for (int c = 0; c < ws.n; ++c) u[ws.ib_var_of_col[c]] = y[c];
}

}  // namespace hqp::detail::implicit_basis
