// Equality-only stacks: the fast recursion of paper Sec. VI, eq. (30)-(31),
//   u_k = u_{k-1} + Z_{k-1} Y_k L_k^{-1} V_k^T (e_k - J_k u_{k-1}),
// computed on the stacked rows. Y is never formed: the Householder reflections
// of level k are applied, as one compact-WY block, to the rows of the levels
// below, which gives J_{k+1} Z_k directly; u is recovered at the end by
// applying the reflections to y (O(n r)).
//
// The problems are small (n ~ 30-100, a few rows per level): the products are
// hand-written on packets of 8 doubles instead of going through Eigen's GEMM,
// whose packing and dispatch cost more than the flops at these sizes. The
// stacked rows are stored column-major so that the bulk of the work, the WY
// block applied to the rows below, runs on packets of 8 rows with no
// horizontal sums; the buffers are padded (Workspace::eq_ldr, eq_ld) so that
// every packet lies inside them.
#include "equality_fast_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hqp::detail {

namespace {

constexpr int kLanes = kEqLanes;
using Packet = Eigen::Matrix<double, kLanes, 1>;
using PacketMap = Eigen::Map<Packet>;
using ConstPacketMap = Eigen::Map<const Packet>;

inline int packets(int len) { return (len + kLanes - 1) / kLanes; }

/// laneMask(v): v ones, then zeros.
constexpr double kMaskTable[2 * kLanes] = {1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0};
inline Packet laneMask(int valid) { return ConstPacketMap(kMaskTable + kLanes - valid); }

// --- contiguous vectors (columns of V, rows of S): packets along the vector ---

/// d[q] = x . V_q for C columns of V (stride ldv), over np packets: x is read once.
template <int C>
inline void dotColumns(const double* x, const double* V, int ldv, int np, double* d) {
  Packet acc[C];
  for (int q = 0; q < C; ++q) acc[q].setZero();
  for (int p = 0; p < np; ++p) {
    const Packet xp = ConstPacketMap(x + kLanes * p);
    for (int q = 0; q < C; ++q) acc[q] += xp.cwiseProduct(ConstPacketMap(V + q * ldv + kLanes * p));
  }
  for (int q = 0; q < C; ++q) d[q] = acc[q].sum();
}

/// d[0:r) = x^T V[:, 0:r), four columns per pass over x.
inline void dotAll(const double* x, const double* V, int ldv, int np, int r, double* d) {
  int q = 0;
  for (; q + 4 <= r; q += 4) dotColumns<4>(x, V + q * ldv, ldv, np, d + q);
  switch (r - q) {
    case 3: dotColumns<3>(x, V + q * ldv, ldv, np, d + q); break;
    case 2: dotColumns<2>(x, V + q * ldv, ldv, np, d + q); break;
    case 1: dotColumns<1>(x, V + q * ldv, ldv, np, d + q); break;
    default: break;
  }
}

// --- packets of 8 rows of the column-major stacked rows (column stride ldx) ---

/// XV_q = sum_{c in [c_first, len)} X[:, c] V[c, q] for C columns of V.
template <int C>
inline void rowsTimesV(const double* X, int ldx, const double* V, int ldv, int c_first, int len, double* XV) {
  Packet acc[C];
  for (int q = 0; q < C; ++q) acc[q].setZero();
  for (int c = c_first; c < len; ++c) {
    const Packet x = ConstPacketMap(X + static_cast<std::ptrdiff_t>(c) * ldx);
    for (int q = 0; q < C; ++q) acc[q] += V[c + q * ldv] * x;
  }
  for (int q = 0; q < C; ++q) PacketMap(XV + kLanes * q) = acc[q];
}

/// X[:, c] -= sum_q W_q V[c, q] for C columns of V, c in [c_first, len).
template <int C>
inline void rowsMinusWVt(double* X, int ldx, const double* V, int ldv, int c_first, int len, const double* W) {
  Packet w[C];
  for (int q = 0; q < C; ++q) w[q] = ConstPacketMap(W + kLanes * q);
  for (int c = c_first; c < len; ++c) {
    PacketMap x(X + static_cast<std::ptrdiff_t>(c) * ldx);
    Packet t = x;
    for (int q = 0; q < C; ++q) t -= V[c + q * ldv] * w[q];
    x = t;
  }
}

/// The reflections of one level in compact WY form, H_0 H_1 ... H_{r-1} = I - V T V^T
/// (LAPACK larft, forward), V unit lower trapezoidal. T is stored by rows (upper
/// triangular, zero below the diagonal).
struct LevelReflector {
  const double* V;  ///< V(0, 0): the level's first column at its first free row (stride ld)
  const double* T;  ///< T(0, 0), row stride ld
  int ld;
  int nf;           ///< free columns of the level (rows of V)
};

/// X <- X H_0 ... H_{r-1} = X - ((X V) T) V^T for a packet of 8 rows (X: their
/// first free column). Reflection q is zero above its row q, so chunk j0 of the
/// products starts at column j0.
inline void applyToRowPacket(const LevelReflector& H, int r, double* X, int ldx, double* XV, double* W) {
  constexpr int kChunk = 8;  // reflections whose X V stays in registers
  for (int j0 = 0; j0 < r; j0 += kChunk) {
    const double* Vj = H.V + static_cast<std::ptrdiff_t>(j0) * H.ld;
    double* out = XV + kLanes * j0;
    switch (std::min(kChunk, r - j0)) {
      case 8: rowsTimesV<8>(X, ldx, Vj, H.ld, j0, H.nf, out); break;
      case 7: rowsTimesV<7>(X, ldx, Vj, H.ld, j0, H.nf, out); break;
      case 6: rowsTimesV<6>(X, ldx, Vj, H.ld, j0, H.nf, out); break;
      case 5: rowsTimesV<5>(X, ldx, Vj, H.ld, j0, H.nf, out); break;
      case 4: rowsTimesV<4>(X, ldx, Vj, H.ld, j0, H.nf, out); break;
      case 3: rowsTimesV<3>(X, ldx, Vj, H.ld, j0, H.nf, out); break;
      case 2: rowsTimesV<2>(X, ldx, Vj, H.ld, j0, H.nf, out); break;
      default: rowsTimesV<1>(X, ldx, Vj, H.ld, j0, H.nf, out); break;
    }
  }
  // W_j = sum_{q <= j} XV_q T(q, j)
  for (int j = 0; j < r; ++j) {
    Packet s = H.T[j] * ConstPacketMap(XV);
    for (int q = 1; q <= j; ++q) s += H.T[static_cast<std::ptrdiff_t>(q) * H.ld + j] * ConstPacketMap(XV + kLanes * q);
    PacketMap(W + kLanes * j) = s;
  }
  for (int j0 = 0; j0 < r; j0 += kChunk) {
    const double* Vj = H.V + static_cast<std::ptrdiff_t>(j0) * H.ld;
    const double* in = W + kLanes * j0;
    switch (std::min(kChunk, r - j0)) {
      case 8: rowsMinusWVt<8>(X, ldx, Vj, H.ld, j0, H.nf, in); break;
      case 7: rowsMinusWVt<7>(X, ldx, Vj, H.ld, j0, H.nf, in); break;
      case 6: rowsMinusWVt<6>(X, ldx, Vj, H.ld, j0, H.nf, in); break;
      case 5: rowsMinusWVt<5>(X, ldx, Vj, H.ld, j0, H.nf, in); break;
      case 4: rowsMinusWVt<4>(X, ldx, Vj, H.ld, j0, H.nf, in); break;
      case 3: rowsMinusWVt<3>(X, ldx, Vj, H.ld, j0, H.nf, in); break;
      case 2: rowsMinusWVt<2>(X, ldx, Vj, H.ld, j0, H.nf, in); break;
      default: rowsMinusWVt<1>(X, ldx, Vj, H.ld, j0, H.nf, in); break;
    }
  }
}

/// Rows [0, count) of X (column stride ldx) <- X (I - tau v v^T), v supported on
/// [c_first, len). The lanes past count in the last packet are read and written
/// back unchanged (their update is masked to zero).
inline void reflectRows(double* X, int ldx, int count, const double* v, int c_first, int len, double tau) {
  for (int p = 0; p < packets(count); ++p) {
    double* Xp = X + kLanes * p;
    Packet d0 = Packet::Zero(), d1 = Packet::Zero();  // two chains: the sum is latency-bound
    int c = c_first;
    for (; c + 1 < len; c += 2) {
      d0 += v[c] * ConstPacketMap(Xp + static_cast<std::ptrdiff_t>(c) * ldx);
      d1 += v[c + 1] * ConstPacketMap(Xp + static_cast<std::ptrdiff_t>(c + 1) * ldx);
    }
    if (c < len) d0 += v[c] * ConstPacketMap(Xp + static_cast<std::ptrdiff_t>(c) * ldx);
    Packet d = tau * (d0 + d1);
    if (count - kLanes * p < kLanes) d = d.cwiseProduct(laneMask(count - kLanes * p));
    for (c = c_first; c < len; ++c) PacketMap(Xp + static_cast<std::ptrdiff_t>(c) * ldx) -= v[c] * d;
  }
}

}  // namespace

Status solveEqualityOnly(Workspace& ws, const SolverOptions& options) {
  const Problem& p = *ws.problem;
  const int n = ws.n;
  const int ld = ws.eq_ld;
  const int ldr = ws.eq_ldr;
  const int total = ws.level_offset[ws.levels];
  const double threshold = options.rank_threshold;
  double* const M = ws.eq_M.data();  // column-major, stride ldr
  double* const V = ws.eq_V.data();  // column j: reflection of coordinate j (stride ld)
  double* const T = ws.eq_T.data();  // row-major, stride ld
  double* const y = ws.eq_y.data();
  double* const b = ws.eq_b.data();
  double* const f = ws.eq_f.data();
  auto& S = ws.eq_S;
  for (int k = 0; k < ws.levels; ++k) {
    const int m = ws.level_rows[k];
    if (m == 0) continue;
    ws.eq_M.middleRows(ws.level_offset[k], m) = p.levels[k].A;
    ws.eq_b.segment(ws.level_offset[k], m) = p.levels[k].lb;
  }
  // The padding rows must be zero for the packet kernels (a NaN of a failed
  // solve would otherwise survive in them).
  ws.eq_M.bottomRows(ldr - total).setZero();
  auto at = [&](int g, int c) -> double& { return M[g + static_cast<std::ptrdiff_t>(c) * ldr]; };

  int c0 = 0;  // columns (coordinates) fixed by the levels above
  for (int k = 0; k < ws.levels; ++k) {
    const int o = ws.level_offset[k];
    const int m = ws.level_rows[k];
    Block& B = ws.blocks[2 * k + 1];
    B.rows.clear();
    for (int i = 0; i < m; ++i) {
      B.rows.push_back(o + i);
      ws.rows[o + i].block = 2 * k + 1;
    }
    B.c0 = c0;
    B.r = 0;
    if (m == 0) continue;
    const int nf = n - c0;
    double* const Mc0 = M + static_cast<std::ptrdiff_t>(c0) * ldr;  // column c0
    // Row-wise reduction of the level (eq. 19), rank decided row by row: each
    // reflection is applied at once to the level's next rows.
    int r = 0;
    ws.nrows.clear();
    for (int i = 0; i < m; ++i) {
      const int g = o + i;
      if (r >= nf) {
        ws.nrows.push_back(i);
        continue;
      }
      double rho2a = 0, rho2b = 0;
      int c = r;
      for (; c + 1 < nf; c += 2) {
        const double xa = at(g, c0 + c), xb = at(g, c0 + c + 1);
        rho2a += xa * xa;
        rho2b += xb * xb;
      }
      if (c < nf) rho2a += at(g, c0 + c) * at(g, c0 + c);
      const double rho = std::sqrt(rho2a + rho2b);
      if (rho > threshold * std::max(1.0, ws.rows[g].norm)) {
        // Reflection H_r mapping the row's x[r:] to beta e_0 (x H_r = [.., beta, 0 ...]).
        const double alpha = at(g, c0 + r);
        const double beta = alpha >= 0 ? -rho : rho;
        const double tau = (beta - alpha) / beta;
        double* v = V + static_cast<std::ptrdiff_t>(c0 + r) * ld + c0;  // column c0 + r from row c0
        std::fill(v, v + r, 0.0);
        v[r] = 1.0;
        const double scale = 1.0 / (alpha - beta);
        for (int j = r + 1; j < nf; ++j) {
          double& x = at(g, c0 + j);
          v[j] = x * scale;
          x = 0.0;
        }
        at(g, c0 + r) = beta;
        ws.eq_tau[c0 + r] = tau;
        // T(0:r, r) = -tau T(0:r, 0:r) V(:, 0:r)^T v_r (larft), T by rows.
        double* Tr = T + static_cast<std::ptrdiff_t>(r) * ld;
        std::fill(Tr, Tr + r, 0.0);
        Tr[r] = tau;
        if (r > 0) {
          double* d = ws.eq_d.data();
          dotAll(v, V + static_cast<std::ptrdiff_t>(c0) * ld + c0, ld, packets(nf), r, d);
          for (int a = 0; a < r; ++a) {
            double s = 0;
            for (int q = a; q < r; ++q) s += T[static_cast<std::ptrdiff_t>(a) * ld + q] * d[q];
            T[static_cast<std::ptrdiff_t>(a) * ld + r] = -tau * s;
          }
        }
        if (i + 1 < m) reflectRows(Mc0 + g + 1, ldr, m - i - 1, v, r, nf, tau);
        ws.lrow_of[r] = i;
        ++r;
      } else {
        for (c = r; c < nf; ++c) at(g, c0 + c) = 0.0;
        ws.nrows.push_back(i);
      }
    }
    B.r = r;
    // Levels below see this level's reflections as one block: J Z_k = J Z_{k-1} (I - V T V^T).
    // When the level takes the last free columns, the rows below have nothing left to
    // decide (their multipliers read A, not M) and are not transformed.
    if (r > 0 && c0 + r < n) {
      const LevelReflector H{V + static_cast<std::ptrdiff_t>(c0) * ld + c0, T, ld, nf};
      const int first = o + m;
      for (int pk = 0; pk < packets(total - first); ++pk)
        applyToRowPacket(H, r, Mc0 + first + kLanes * pk, ldr, ws.eq_XV.data(), ws.eq_XV.data() + kLanes * r);
    }
    // Targets of the level in its coordinates: e_k - M_k y_{<k} (eq. 31), in place in b.
    for (int pk = 0; pk < packets(m) && c0 > 0; ++pk) {
      Packet s0 = ConstPacketMap(b + o + kLanes * pk), s1 = Packet::Zero();
      int c = 0;
      for (; c + 1 < c0; c += 2) {
        s0 -= y[c] * ConstPacketMap(M + o + kLanes * pk + static_cast<std::ptrdiff_t>(c) * ldr);
        s1 -= y[c + 1] * ConstPacketMap(M + o + kLanes * pk + static_cast<std::ptrdiff_t>(c + 1) * ldr);
      }
      if (c < c0) s0 -= y[c] * ConstPacketMap(M + o + kLanes * pk + static_cast<std::ptrdiff_t>(c) * ldr);
      s0 += s1;
      const int valid = std::min(kLanes, m - kLanes * pk);
      for (int l = 0; l < valid; ++l) b[o + kLanes * pk + l] = s0[l];
    }
    // W order (L rows, then N rows): the level's own columns and targets, by rows.
    const int nN = static_cast<int>(ws.nrows.size());
    int* const order = ws.eq_lrow.data() + o;
    for (int q = 0; q < r; ++q) order[q] = ws.lrow_of[q];
    for (int q = 0; q < nN; ++q) order[r + q] = ws.nrows[q];
    const int rpad = kLanes * packets(r);
    for (int q = 0; q < m; ++q) {
      double* sq = S.row(o + q).data();
      const int g = o + order[q];
      for (int c = 0; c < r; ++c) sq[c] = at(g, c0 + c);
      std::fill(sq + r, sq + rpad, 0.0);
      f[o + q] = b[g];
    }
    // Fold the N rows into the L rows from the left (the level's least squares needs
    // an orthogonal left side): for pp = r-1 .. 0, one reflection over L row pp and
    // every N row zeroes the N rows' column pp. L stays lower triangular because the
    // N rows are already zero beyond pp. The reflections (v in eq_F's column c0 + pp,
    // rows o ..) are what W of eq. (19) holds; the multipliers apply them.
    if (r > 0 && nN > 0) {
      double* const N0 = S.row(o + r).data();
      for (int pp = r - 1; pp >= 0; --pp) {
        double* lr = S.row(o + pp).data();
        double* fv = ws.eq_F.col(c0 + pp).data() + o;
        const double a = lr[pp];
        double sigma = 0;
        for (int q = 0; q < nN; ++q) sigma += N0[q * ld + pp] * N0[q * ld + pp];
        if (sigma <= std::numeric_limits<double>::min()) {
          ws.eq_ftau[c0 + pp] = 0.0;
          std::fill(fv, fv + nN, 0.0);
          continue;
        }
        const double rho = std::sqrt(a * a + sigma);
        const double beta = a >= 0 ? -rho : rho;
        const double tau = (beta - a) / beta;
        const double scale = 1.0 / (a - beta);
        for (int q = 0; q < nN; ++q) fv[q] = N0[q * ld + pp] * scale;
        ws.eq_ftau[c0 + pp] = tau;
        // Columns 0..pp of the rows (whole packets: the entries beyond pp are zero in
        // every row involved and stay so): s = lr + sum_q v_q N_q, then rows -= tau v s.
        for (int pk = 0; pk < packets(pp + 1); ++pk) {
          Packet s = ConstPacketMap(lr + kLanes * pk);
          for (int q = 0; q < nN; ++q) s += fv[q] * ConstPacketMap(N0 + q * ld + kLanes * pk);
          s *= tau;
          PacketMap(lr + kLanes * pk) -= s;
          for (int q = 0; q < nN; ++q) PacketMap(N0 + q * ld + kLanes * pk) -= fv[q] * s;
        }
        double sf = f[o + pp];
        for (int q = 0; q < nN; ++q) sf += fv[q] * f[o + r + q];
        sf *= tau;
        f[o + pp] -= sf;
        for (int q = 0; q < nN; ++q) f[o + r + q] -= fv[q] * sf;
        lr[pp] = beta;
        for (int q = 0; q < nN; ++q) N0[q * ld + pp] = 0.0;
      }
    }
    // Forward substitution on the L rows: y_k = L_k^{-1} f_k, eq. (31).
    for (int pp = 0; pp < r; ++pp) {
      const double* lr = S.row(o + pp).data();
      double s = f[o + pp];
      for (int q = 0; q < pp; ++q) s -= lr[q] * y[c0 + q];
      y[c0 + pp] = s / lr[pp];
    }
    c0 += r;
  }
  ws.eq_rank = c0;
  // u = Y y, Y = H_0 H_1 ... H_{c0-1}: the coordinates beyond c0 stay 0 (minimum norm).
  std::fill(y + c0, y + ld, 0.0);
  for (int pp = c0 - 1; pp >= 0; --pp) {
    const double* v = V + static_cast<std::ptrdiff_t>(pp) * ld + pp;
    const int np = packets(n - pp);
    double dv;
    dotColumns<1>(y + pp, v, ld, np, &dv);
    dv *= ws.eq_tau[pp];
    for (int pk = 0; pk < np; ++pk) PacketMap(y + pp + kLanes * pk) -= dv * ConstPacketMap(v + kLanes * pk);
  }
  ws.u = ws.eq_y.head(n);
  return Status::Optimal;
}

void equalityMultipliers(Workspace& ws, int k, Eigen::Ref<Eigen::VectorXd> lambda) {
  // Eq. (39) on the stacked factorisation: g = -A_k^T w_k in Y coordinates,
  // then back-substitution level by level with L_j^T and the M_j part.
  const int n = ws.n;
  const Problem& p = *ws.problem;
  lambda.setZero();
  const int o = ws.level_offset[k];
  const Level& Lk = p.levels[k];
  ws.g.setZero();
  for (int i = 0; i < Lk.rows(); ++i) {
    const double w = ws.rowDot(o + i, ws.u) - Lk.lb[i];
    lambda[o + i] = w;
    ws.addRowTo(o + i, -w, ws.g);
  }
  // g_y = Y^T g = H_{r-1} ... H_0 g
  for (int pp = 0; pp < ws.eq_rank; ++pp) {
    auto v = ws.eq_V.col(pp).segment(pp, n - pp);
    auto x = ws.g.tail(n - pp);
    const double d = v.dot(x);
    x.noalias() -= (ws.eq_tau[pp] * d) * v;
  }
  const auto& M = ws.eq_M;
  const auto& S = ws.eq_S;
  for (int j = k - 1; j >= 0; --j) {
    const Block& B = ws.blocks[2 * j + 1];
    const int r = B.r, c0 = B.c0, oj = ws.level_offset[j], m = ws.level_rows[j];
    if (m == 0) continue;
    const int* order = ws.eq_lrow.data() + oj;  // L rows, then N rows
    // mu = L_j^-T g_j (L_j: the folded rows oj .. oj + r of S).
    auto z = ws.lam_rows.head(m);
    for (int pp = r - 1; pp >= 0; --pp) {
      double s = ws.g[c0 + pp];
      for (int q = pp + 1; q < r; ++q) s -= S(oj + q, pp) * z[q];
      z[pp] = s / S(oj + pp, pp);
    }
    // lambda_j = W_j [mu; 0]: the fold's reflections, the last applied first undone ...
    const int nN = m - r;
    z.tail(nN).setZero();
    if (nN > 0)
      for (int pp = 0; pp < r; ++pp) {
        const double tau = ws.eq_ftau[c0 + pp];
        if (tau == 0.0) continue;
        const auto fv = ws.eq_F.col(c0 + pp).segment(oj, nN);
        const double s = tau * (z[pp] + fv.dot(z.tail(nN)));
        z[pp] -= s;
        z.tail(nN) -= s * fv;
      }
    // ... then the row order of the level.
    for (int q = 0; q < m; ++q) lambda[oj + order[q]] = z[q];
    // g_{<j} -= M_j^T lambda_j: the M part of the level's rows is not touched by the fold.
    if (c0 > 0) ws.g.head(c0).noalias() -= M.block(oj, 0, m, c0).transpose() * lambda.segment(oj, m);
  }
}

}  // namespace hqp::detail
