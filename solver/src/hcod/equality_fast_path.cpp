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

#include "decomposition.hpp"  // kLeftQrPivotMargin

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace hqp::detail {

namespace {

constexpr int kLanes = kEqLanes;
using Packet = Eigen::Matrix<double, kLanes, 1>;
using PacketMap = Eigen::Map<Packet>;
using ConstPacketMap = Eigen::Map<const Packet>;

inline int packets(int len) { return (len + kLanes - 1) / kLanes; }

// Register budget of the WY block's kernels (rowsTimesV, rowsMinusWVt): kWyPackets x
// kWyChunk packet accumulators plus kWyPackets packets of the rows. With AVX-512 (32
// registers of 8 doubles) two packets share each load of V and eight reflections stay in
// registers. With AVX2 (16 registers of 4 doubles: a packet is two) that spills; one packet
// and six reflections fill 15 registers. Measured on Zen 3 (hqp-bench, binaries alternated,
// 2026-12-24): paper 36 x 6 8.0 -> 7.4 us, paper-50 30.5 -> 26.4 us; 2 x 3, 2 x 4, 1 x 4,
// 1 x 5 in between, 1 x 7 and 1 x 8 slower than 2 x 8 (paper-50 43-47 us).
#if defined(__AVX512F__)
constexpr int kWyPackets = 2;
constexpr int kWyChunk = 8;
#else
constexpr int kWyPackets = 1;
constexpr int kWyChunk = 6;
#endif

/// laneMask(v): v ones, then zeros.
constexpr double kMaskTable[2 * kLanes] = {1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0};
inline Packet laneMask(int valid) { return ConstPacketMap(kMaskTable + kLanes - valid); }

/// Calls f(q, std::integral_constant<int, w>) over the columns [0, r) in groups
/// of G (w = G) and then the remainder (0 < w < G): the kernels take the group
/// width as a template argument, their accumulators in registers.
template <int W, typename F>
inline void callWidth(int q, int w, F& f) {
  if constexpr (W > 0) {
    if (w == W) f(q, std::integral_constant<int, W>{});
    else callWidth<W - 1>(q, w, f);
  }
}
template <int G, typename F>
inline void inGroups(int r, F&& f) {
  int q = 0;
  for (; q + G <= r; q += G) f(q, std::integral_constant<int, G>{});
  if (q < r) callWidth<G - 1>(q, r - q, f);
}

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
  inGroups<4>(r, [&](int q, auto w) { dotColumns<decltype(w)::value>(x, V + q * ldv, ldv, np, d + q); });
}

/// x -= sum_q w[q] V_q for C columns of V, over np packets: x is read and written once.
template <int C>
inline void subtractColumns(double* x, const double* V, int ldv, int np, const double* w) {
  for (int p = 0; p < np; ++p) {
    Packet xp = ConstPacketMap(x + kLanes * p);
    for (int q = 0; q < C; ++q) xp -= w[q] * ConstPacketMap(V + q * ldv + kLanes * p);
    PacketMap(x + kLanes * p) = xp;
  }
}

/// x -= V[:, 0:r) w, four columns per pass over x.
inline void subtractAll(double* x, const double* V, int ldv, int np, int r, const double* w) {
  inGroups<4>(r, [&](int q, auto c) { subtractColumns<decltype(c)::value>(x, V + q * ldv, ldv, np, w + q); });
}

// --- packets of 8 rows of the column-major stacked rows (column stride ldx) ---

/// For P consecutive packets of rows (P = 2 shares each load of V between two):
/// XV(q, p) = sum_{c in [c_first, len)} X_p[:, c] V[c, q] for C columns of V,
/// stored at XV + kLanes (q P + p).
template <int P, int C>
inline void rowsTimesV(const double* X, int ldx, const double* V, int ldv, int c_first, int len, double* XV) {
  Packet acc[P][C];
  for (int p = 0; p < P; ++p)
    for (int q = 0; q < C; ++q) acc[p][q].setZero();
  for (int c = c_first; c < len; ++c) {
    Packet x[P];
    for (int p = 0; p < P; ++p) x[p] = ConstPacketMap(X + kLanes * p + static_cast<std::ptrdiff_t>(c) * ldx);
    for (int q = 0; q < C; ++q) {
      const double vq = V[c + q * ldv];
      for (int p = 0; p < P; ++p) acc[p][q] += vq * x[p];
    }
  }
  for (int p = 0; p < P; ++p)
    for (int q = 0; q < C; ++q) PacketMap(XV + kLanes * (q * P + p)) = acc[p][q];
}

/// X_p[:, c] -= sum_q W(q, p) V[c, q] for C columns of V, c in [c_first, len).
template <int P, int C>
inline void rowsMinusWVt(double* X, int ldx, const double* V, int ldv, int c_first, int len, const double* W) {
  Packet w[P][C];
  for (int p = 0; p < P; ++p)
    for (int q = 0; q < C; ++q) w[p][q] = ConstPacketMap(W + kLanes * (q * P + p));
  for (int c = c_first; c < len; ++c)
    for (int p = 0; p < P; ++p) {
      PacketMap x(X + kLanes * p + static_cast<std::ptrdiff_t>(c) * ldx);
      Packet t = x;
      for (int q = 0; q < C; ++q) t -= V[c + q * ldv] * w[p][q];
      x = t;
    }
}

/// The reflections of one level in compact WY form, H_0 H_1 ... H_{r-1} = I - V T V^T
/// (LAPACK larft, forward), V unit lower trapezoidal. T is upper triangular, by
/// columns, zero below the diagonal (T v is a sum of packet columns).
struct LevelReflector {
  const double* V;  ///< V(0, 0): the level's first column at its first free row (stride ld)
  const double* T;  ///< T(0, 0), column stride ld
  int ld;
  int nf;           ///< free columns of the level (rows of V)
};

/// X <- X H_0 ... H_{r-1} = X - ((X V) T) V^T for P packets of 8 rows (X: their
/// first free column). Reflection q is zero above its row q, so chunk j0 of the
/// products starts at column j0. Scratch XV and W: kLanes r P each.
template <int P>
inline void applyToRowPackets(const LevelReflector& H, int r, double* X, int ldx, double* XV, double* W) {
  constexpr int kChunk = kWyChunk;  // reflections whose X V stays in registers
  inGroups<kChunk>(r, [&](int j0, auto w) {
    rowsTimesV<P, decltype(w)::value>(X, ldx, H.V + static_cast<std::ptrdiff_t>(j0) * H.ld, H.ld, j0, H.nf,
                                      XV + kLanes * P * j0);
  });
  // W(j, p) = sum_{q <= j} XV(q, p) T(q, j)
  for (int j = 0; j < r; ++j) {
    const double* Tj = H.T + static_cast<std::ptrdiff_t>(j) * H.ld;
    for (int p = 0; p < P; ++p) {
      Packet s = Tj[0] * ConstPacketMap(XV + kLanes * p);
      for (int q = 1; q <= j; ++q) s += Tj[q] * ConstPacketMap(XV + kLanes * (q * P + p));
      PacketMap(W + kLanes * (j * P + p)) = s;
    }
  }
  inGroups<kChunk>(r, [&](int j0, auto w) {
    rowsMinusWVt<P, decltype(w)::value>(X, ldx, H.V + static_cast<std::ptrdiff_t>(j0) * H.ld, H.ld, j0, H.nf,
                                        W + kLanes * P * j0);
  });
}

/// Rows [0, count) of X (column stride ldx) <- X (I - tau v v^T), v supported on
/// [c_first, len); rn[0, count) receives the rows' squared norms over (c_first, len),
/// the rank test of the next row. The lanes past count in the last packet are
/// read and written back unchanged (their update is masked to zero). This is the
/// sequential part of the level (each row waits for the previous reflection), so
/// the sums run in four chains.
inline void reflectRows(double* X, int ldx, int count, const double* v, int c_first, int len, double tau,
                        double* rn) {
  auto col = [&](double* Xp, int c) { return PacketMap(Xp + static_cast<std::ptrdiff_t>(c) * ldx); };
  for (int p = 0; p < packets(count); ++p) {
    double* Xp = X + kLanes * p;
    Packet d[4] = {Packet::Zero(), Packet::Zero(), Packet::Zero(), Packet::Zero()};
    int c = c_first;
    for (; c + 3 < len; c += 4)
      for (int t = 0; t < 4; ++t) d[t] += v[c + t] * col(Xp, c + t);
    for (; c < len; ++c) d[0] += v[c] * col(Xp, c);
    Packet dt = tau * ((d[0] + d[1]) + (d[2] + d[3]));
    if (count - kLanes * p < kLanes) dt = dt.cwiseProduct(laneMask(count - kLanes * p));
    col(Xp, c_first) -= v[c_first] * dt;
    Packet s[4] = {Packet::Zero(), Packet::Zero(), Packet::Zero(), Packet::Zero()};
    c = c_first + 1;
    for (; c + 3 < len; c += 4)
      for (int t = 0; t < 4; ++t) {
        auto x = col(Xp, c + t);
        const Packet xn = x - v[c + t] * dt;
        x = xn;
        s[t] += xn.cwiseProduct(xn);
      }
    for (; c < len; ++c) {
      auto x = col(Xp, c);
      const Packet xn = x - v[c] * dt;
      x = xn;
      s[0] += xn.cwiseProduct(xn);
    }
    PacketMap(rn + kLanes * p) = (s[0] + s[1]) + (s[2] + s[3]);
  }
}

/// rn[0, count) = squared norms of rows [0, count) of X over columns [0, len).
inline void rowSquaredNorms(const double* X, int ldx, int count, int len, double* rn) {
  for (int p = 0; p < packets(count); ++p) {
    Packet s0 = Packet::Zero(), s1 = Packet::Zero();
    int c = 0;
    for (; c + 1 < len; c += 2) {
      const Packet xa = ConstPacketMap(X + kLanes * p + static_cast<std::ptrdiff_t>(c) * ldx);
      const Packet xb = ConstPacketMap(X + kLanes * p + static_cast<std::ptrdiff_t>(c + 1) * ldx);
      s0 += xa.cwiseProduct(xa);
      s1 += xb.cwiseProduct(xb);
    }
    if (c < len) {
      const Packet xa = ConstPacketMap(X + kLanes * p + static_cast<std::ptrdiff_t>(c) * ldx);
      s0 += xa.cwiseProduct(xa);
    }
    PacketMap(rn + kLanes * p) = s0 + s1;
  }
}

/// X_q[0, np packets) -= s[q] v for C columns of X (stride ldx): v is read once.
template <int C>
inline void axpyColumns(double* X, int ldx, const double* v, int np, const double* s) {
  for (int p = 0; p < np; ++p) {
    const Packet vp = ConstPacketMap(v + kLanes * p);
    for (int q = 0; q < C; ++q) {
      PacketMap x(X + static_cast<std::ptrdiff_t>(q) * ldx + kLanes * p);
      x -= s[q] * vp;
    }
  }
}

/// b[o, o + m) <- e_k - M_k y_{<k}: the level's targets in its coordinates (eq. 31), in place.
void levelTargets(Workspace& ws, int o, int m, int c0) {
  const double* const M = ws.eq_M.data();
  const double* const y = ws.eq_y.data();
  double* const b = ws.eq_b.data();
  const int ldr = ws.eq_ldr;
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
}

/// The last level (no rows below it) when it has at least as many rows as free
/// columns: its least squares min ||D z - t||, D = M_k[:, c0:] (m x nf), t its
/// targets, by a Householder QR from the left, D = Q [R; 0], z = R^{-1} (Q^T t)_{0:nf},
/// written to y[c0, n). As in buildBlock's left QR (decomposition.cpp,
/// factorizeByLeftQr): a level that takes every free column needs no choice of
/// its columns of Y, so the level forms no reflection of Y (no V, no T, nothing
/// for u's recovery), no row-by-row reduction and no fold of its m - nf
/// dependent rows into L; nothing after it reads them (the multipliers of a
/// level read the levels above it only). Returns false, with M and b untouched,
/// when a pivot is not clearly above the rank threshold (kLeftQrPivotMargin): the
/// row-wise reduction then decides the rank. D and t are reduced in ws.eq_X.
bool lastLevelByLeftQr(Workspace& ws, int o, int m, int c0, double threshold) {
  const int nf = ws.n - c0;
  const int ldr = ws.eq_ldr;
  const int ldx = (m + 2 * kLanes - 2) / kLanes * kLanes;  // >= m + kLanes - 1: a packet from any row fits
  double* const X = ws.eq_X.data();
  double max_norm = 0.0;
  for (int i = 0; i < m; ++i) max_norm = std::max(max_norm, ws.rows[o + i].norm);
  const double safe = kLeftQrPivotMargin * threshold * std::max(1.0, max_norm);
  // Columns 0..nf-1: D; column nf: t. The rows past m are zero, so that the
  // packets' extra lanes add nothing to the dots and stay zero in the updates.
  for (int c = 0; c <= nf; ++c) {
    const double* src = c < nf ? ws.eq_M.data() + o + static_cast<std::ptrdiff_t>(c0 + c) * ldr : ws.eq_b.data() + o;
    double* dst = X + static_cast<std::ptrdiff_t>(c) * ldx;
    std::copy(src, src + m, dst);
    std::fill(dst + m, dst + ldx, 0.0);
  }
  double* const d = ws.eq_d.data();  // >= n + 1 entries
  for (int j = 0; j < nf; ++j) {
    double* xj = X + static_cast<std::ptrdiff_t>(j) * ldx;
    double* v = xj + j + 1;  // the reflection's vector below its leading 1
    const int np = packets(m - j - 1);
    Packet s0 = Packet::Zero(), s1 = Packet::Zero();
    int p = 0;
    for (; p + 1 < np; p += 2) {
      const Packet a = ConstPacketMap(v + kLanes * p), bb = ConstPacketMap(v + kLanes * (p + 1));
      s0 += a.cwiseProduct(a);
      s1 += bb.cwiseProduct(bb);
    }
    if (p < np) s0 += ConstPacketMap(v + kLanes * p).cwiseProduct(ConstPacketMap(v + kLanes * p));
    const double sigma = (s0 + s1).sum();
    const double alpha = xj[j];
    double beta = alpha, tau = 0.0;
    if (sigma > 0.0) {
      const double rho = std::sqrt(alpha * alpha + sigma);
      beta = alpha >= 0 ? -rho : rho;
      tau = (beta - alpha) / beta;
      const double scale = 1.0 / (alpha - beta);
      for (int q = 0; q < np; ++q) PacketMap(v + kLanes * q) *= scale;
    }
    if (!(std::abs(beta) > safe)) return false;
    xj[j] = beta;
    if (tau == 0.0) continue;
    // Columns j+1 .. nf (the targets last): x <- (I - tau [1; v][1; v]^T) x.
    inGroups<4>(nf - j, [&](int q0, auto w) {
      constexpr int C = decltype(w)::value;
      double* xc = X + static_cast<std::ptrdiff_t>(j + 1 + q0) * ldx;
      dotColumns<C>(v, xc + j + 1, ldx, np, d);
      for (int q = 0; q < C; ++q) {
        d[q] = tau * (d[q] + xc[static_cast<std::ptrdiff_t>(q) * ldx + j]);
        xc[static_cast<std::ptrdiff_t>(q) * ldx + j] -= d[q];
      }
      axpyColumns<C>(xc + j + 1, ldx, v, np, d);
    });
  }
  // R z = (Q^T t)_{0:nf}, by back substitution on R's rows (stride ldx).
  double* const y = ws.eq_y.data() + c0;
  const double* qt = X + static_cast<std::ptrdiff_t>(nf) * ldx;
  for (int j = nf - 1; j >= 0; --j) {
    double s = qt[j];
    for (int c = j + 1; c < nf; ++c) s -= X[j + static_cast<std::ptrdiff_t>(c) * ldx] * y[c];
    y[j] = s / X[j + static_cast<std::ptrdiff_t>(j) * ldx];
  }
  return true;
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
  double* const T = ws.eq_T.data();  // column-major, stride ld
  double* const y = ws.eq_y.data();
  double* const b = ws.eq_b.data();
  double* const f = ws.eq_f.data();
  auto& S = ws.eq_S;
  for (int k = 0; k < ws.levels; ++k) {
    const int m = ws.level_rows[k];
    if (m == 0) continue;
    // By packets (Eigen's block assignment pays its alignment logic per column of
    // a few rows). A column's last packet may run into the next columns of A and
    // into the next rows of M: those are the next level's (copied after) or the
    // padding (zeroed after); near the end of A the copy is scalar.
    const double* A = p.levels[k].A.data();
    const double* A_end = A + static_cast<std::ptrdiff_t>(m) * n;
    double* dst = M + ws.level_offset[k];
    for (int c = 0; c < n; ++c) {
      const double* src = A + static_cast<std::ptrdiff_t>(c) * m;
      double* out = dst + static_cast<std::ptrdiff_t>(c) * ldr;
      int i = 0;
      for (; i + kLanes <= m; i += kLanes) PacketMap(out + i) = ConstPacketMap(src + i);
      if (i < m && src + i + kLanes <= A_end) PacketMap(out + i) = ConstPacketMap(src + i);
      else
        for (; i < m; ++i) out[i] = src[i];
    }
    for (int i = 0; i < m; ++i) b[ws.level_offset[k] + i] = p.levels[k].lb[i];
  }
  // The padding rows (and the copy's overrun into them) are never cleared: every
  // kernel on packets of rows works lane by lane, so a padding lane only ever
  // meets itself, and its results are not read.
  // Row norms for the rank test (prepareRows leaves them to this path).
  rowSquaredNorms(M, ldr, total, n, f);
  bool finite = true;
  for (int g = 0; g < total; ++g) {
    finite = finite && std::isfinite(f[g]);
    ws.rows[g].norm = std::sqrt(f[g]);
  }
  if (!finite) return Status::InvalidInput;  // the caller names the entry (validate())
  auto at = [&](int g, int c) -> double& { return M[g + static_cast<std::ptrdiff_t>(c) * ldr]; };

  int c0 = 0;  // columns (coordinates) fixed by the levels above
  ws.eq_reflected = -1;  // set by the last level's left QR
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
    // Targets of the level in its coordinates: e_k - M_k y_{<k} (eq. 31), in place in b.
    // They read the columns < c0 only, which the level's own reduction leaves as they are.
    levelTargets(ws, o, m, c0);
    if (o + m == total && nf > 0 && m >= nf && lastLevelByLeftQr(ws, o, m, c0, threshold)) {
      B.r = nf;
      ws.eq_reflected = c0;
      c0 = n;
      continue;
    }
    double* const Mc0 = M + static_cast<std::ptrdiff_t>(c0) * ldr;  // column c0
    // Row-wise reduction of the level (eq. 19), rank decided row by row: each
    // reflection is applied at once to the level's next rows.
    int r = 0;
    ws.nrows.clear();
    double* const T_k = T + static_cast<std::ptrdiff_t>(c0) * ld + c0;  // the level's T
    double* const rn = ws.eq_rn.data();  // rn[i]: squared norm of row i beyond the current pivot
    if (nf > 0) rowSquaredNorms(Mc0 + o, ldr, m, nf, rn);
    const int tp = packets(std::min(m, nf));  // packets of the level's T columns
    for (int i = 0; i < m; ++i) {
      const int g = o + i;
      if (r >= nf) {
        ws.nrows.push_back(i);
        continue;
      }
      const double rho = std::sqrt(rn[i]);
      if (rho > threshold * std::max(1.0, ws.rows[g].norm)) {
        // Reflection H_r mapping the row's x[r:] to beta e_0 (x H_r = [.., beta, 0 ...]).
        const double alpha = at(g, c0 + r);
        const double beta = alpha >= 0 ? -rho : rho;
        const double tau = (beta - alpha) / beta;
        // v: zero above r (whole packets, then overwritten from r on; the rows they
        // reach past nf are the zero padding), 1 at r. The row's own entries beyond
        // r are left as they are: only its columns < r + 1 are read again (the copy
        // into S writes the zeros of L).
        double* v = V + static_cast<std::ptrdiff_t>(c0 + r) * ld + c0;  // column c0 + r from row c0
        for (int pk = 0; pk < packets(r); ++pk) PacketMap(v + kLanes * pk).setZero();
        v[r] = 1.0;
        const double scale = 1.0 / (alpha - beta);
        for (int j = r + 1; j < nf; ++j) v[j] = at(g, c0 + j) * scale;
        at(g, c0 + r) = beta;
        ws.eq_tau[c0 + r] = tau;
        // The level's next rows first: the next pivot waits for them, T does not
        // (its column is then computed while the next row's reflection is formed).
        if (i + 1 < m) reflectRows(Mc0 + g + 1, ldr, m - i - 1, v, r, nf, tau, rn + i + 1);
        // T(0:r, r) = -tau T(0:r, 0:r) V(:, 0:r)^T v_r (larft), a sum of T's
        // columns. The columns are zero below their diagonal up to the level's last
        // packet (tp), so that the packets' extra lanes get 0.
        double* Tr = T_k + static_cast<std::ptrdiff_t>(r) * ld;
        for (int pk = r / kLanes; pk < tp; ++pk) PacketMap(Tr + kLanes * pk).setZero();
        if (r > 0) {
          double* d = ws.eq_d.data();
          dotAll(v, V + static_cast<std::ptrdiff_t>(c0) * ld + c0, ld, packets(nf), r, d);
          for (int pk = 0; pk < packets(r); ++pk) {
            Packet t = Packet::Zero();
            for (int j = kLanes * pk; j < r; ++j) t += d[j] * ConstPacketMap(T_k + static_cast<std::ptrdiff_t>(j) * ld + kLanes * pk);
            PacketMap(Tr + kLanes * pk) = -tau * t;
          }
        }
        Tr[r] = tau;
        ws.lrow_of[r] = i;
        ++r;
      } else {
        for (int c = r; c < nf; ++c) at(g, c0 + c) = 0.0;
        ws.nrows.push_back(i);
      }
    }
    B.r = r;
    // Levels below see this level's reflections as one block: J Z_k = J Z_{k-1} (I - V T V^T).
    // When the level takes the last free columns, the rows below have nothing left to
    // decide (their multipliers read A, not M) and are not transformed.
    if (r > 0 && c0 + r < n) {
      const LevelReflector H{V + static_cast<std::ptrdiff_t>(c0) * ld + c0, T_k, ld, nf};
      const int first = o + m;
      const int np = packets(total - first);
      double* const XV = ws.eq_XV.data();
      double* const W = XV + 2 * kLanes * r;
      int pk = 0;
      if constexpr (kWyPackets == 2)
        for (; pk + 2 <= np; pk += 2) applyToRowPackets<2>(H, r, Mc0 + first + kLanes * pk, ldr, XV, W);
      for (; pk < np; ++pk) applyToRowPackets<1>(H, r, Mc0 + first + kLanes * pk, ldr, XV, W);
    }
    // W order (L rows, then N rows): the level's own columns and targets, by rows.
    const int nN = static_cast<int>(ws.nrows.size());
    int* const order = ws.eq_lrow.data() + o;
    for (int q = 0; q < r; ++q) order[q] = ws.lrow_of[q];
    for (int q = 0; q < nN; ++q) order[r + q] = ws.nrows[q];
    // Zero first (whole packets), then the entries: L row q has q + 1 (lower
    // triangular), an N row r (it is zero from its rank test on).
    for (int q = 0; q < m; ++q) {
      double* sq = S.row(o + q).data();
      const int g = o + order[q];
      for (int pk = 0; pk < packets(r); ++pk) PacketMap(sq + kLanes * pk).setZero();
      const int len = q < r ? q + 1 : r;
      for (int c = 0; c < len; ++c) sq[c] = at(g, c0 + c);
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
    // Forward substitution on the L rows: y_k = L_k^{-1} f_k, eq. (31). The
    // reciprocals first: a division would sit on the chain from y_p to y_{p+1}.
    double* const inv = ws.eq_d.data();
    for (int pp = 0; pp < r; ++pp) inv[pp] = 1.0 / S(o + pp, pp);
    for (int pp = 0; pp < r; ++pp) {
      const double* lr = S.row(o + pp).data();
      double s = f[o + pp];
      for (int q = 0; q < pp; ++q) s -= lr[q] * y[c0 + q];
      y[c0 + pp] = s * inv[pp];
    }
    c0 += r;
  }
  ws.eq_rank = c0;
  if (ws.eq_reflected < 0) ws.eq_reflected = c0;
  // u = Y y, Y = H_0 H_1 ... H_{c0-1}: the coordinates beyond c0 stay 0 (minimum norm).
  // Level by level, last first: y[c0:] -= V_k T_k V_k^T y[c0:].
  std::fill(y + c0, y + ld, 0.0);
  for (int k = ws.levels - 1; k >= 0; --k) {
    const Block& B = ws.blocks[2 * k + 1];
    const int r = B.r, ck = B.c0;
    if (r == 0 || ck >= ws.eq_reflected) continue;  // a left QR's coordinates are u's as they are
    const double* Vk = V + static_cast<std::ptrdiff_t>(ck) * ld + ck;
    const double* Tk = T + static_cast<std::ptrdiff_t>(ck) * ld + ck;
    const int np = packets(n - ck);
    double* d = ws.eq_d.data();
    double* w = ws.eq_w.data();
    dotAll(y + ck, Vk, ld, np, r, d);
    for (int pk = 0; pk < packets(r); ++pk) {  // w = T d
      Packet t = Packet::Zero();
      for (int j = kLanes * pk; j < r; ++j) t += d[j] * ConstPacketMap(Tk + static_cast<std::ptrdiff_t>(j) * ld + kLanes * pk);
      PacketMap(w + kLanes * pk) = t;
    }
    subtractAll(y + ck, Vk, ld, np, r, w);
  }
  ws.u = ws.eq_y.head(n);
  return Status::Optimal;
}

void equalitySlacks(Workspace& ws, std::vector<Eigen::VectorXd>& w) {
  // w_k = A_k u - e_k (an equality's slack, computeSlacks' clamp is the identity
  // here), by packets of rows of the column-major A_k, accumulated in eq_b (free
  // after the solve; its kLanes spare entries take the last packet's overrun).
  const Problem& p = *ws.problem;
  const int n = ws.n;
  double* const acc = ws.eq_b.data();
  const double* u = ws.u.data();
  w.resize(ws.levels);
  for (int k = 0; k < ws.levels; ++k) {
    const int m = ws.level_rows[k];
    w[k].resize(m);
    if (m == 0) continue;
    const double* A = p.levels[k].A.data();
    const double* A_end = A + static_cast<std::ptrdiff_t>(m) * n;
    for (int pk = 0; pk < packets(m); ++pk) {
      Packet s0 = Packet::Zero(), s1 = Packet::Zero();  // two chains
      const double* a = A + kLanes * pk;
      int c = 0;
      // Whole packets while they stay inside A (the overrun lanes read the next column).
      for (; c + 1 < n && a + static_cast<std::ptrdiff_t>(c + 1) * m + kLanes <= A_end; c += 2) {
        s0 += u[c] * ConstPacketMap(a + static_cast<std::ptrdiff_t>(c) * m);
        s1 += u[c + 1] * ConstPacketMap(a + static_cast<std::ptrdiff_t>(c + 1) * m);
      }
      s0 += s1;
      PacketMap(acc + kLanes * pk) = s0;
      const int valid = std::min(kLanes, m - kLanes * pk);
      for (; c < n; ++c)
        for (int l = 0; l < valid; ++l) acc[kLanes * pk + l] += u[c] * a[static_cast<std::ptrdiff_t>(c) * m + l];
    }
    for (int i = 0; i < m; ++i) w[k][i] = acc[i] - p.levels[k].lb[i];
  }
}

void equalityMultipliers(Workspace& ws, int k, Eigen::Ref<Eigen::VectorXd> lambda) {
  // Eq. (39) on the stacked factorisation: g = -A_k^T w_k in Y coordinates,
  // then back-substitution level by level with L_j^T and the M_j part.
  const int n = ws.n;
  const Problem& p = *ws.problem;
  lambda.setZero();
  const int o = ws.level_offset[k];
  const Level& Lk = p.levels[k];
  // The levels' A directly: on this path prepareRows makes no row-major copy.
  auto wk = lambda.segment(o, Lk.rows());
  wk.noalias() = Lk.A * ws.u;
  wk -= Lk.lb;
  ws.g.noalias() = Lk.A.transpose() * wk;
  ws.g = -ws.g;
  // g_y = Y^T g = H_{r-1} ... H_0 g, on the coordinates the levels above k read
  // (< c0 of level k): H_p changes coordinates >= p only.
  const int reflected = std::min(ws.eq_reflected, ws.blocks[2 * k + 1].c0);
  for (int pp = 0; pp < reflected; ++pp) {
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
