#include "decomposition.hpp"

#include "block_reflector.hpp"
#include "column_dots.hpp"
#include "plane_rotation.hpp"
#include "small_products.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Householder>

namespace hqp::detail {
namespace {

/// a <- c a + s b,  b <- -s a + c b  (a plane rotation of two rows or columns).
template <typename A, typename B>
void rotate(A&& a, B&& b, double c, double s) {
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    const double x = a[j], y = b[j];
    a[j] = c * x + s * y;
    b[j] = -s * x + c * y;
  }
}


/// Y's columns [c0, c0 + len) <- Y (I - tau v v^T), v = [1; essential].
template <typename Essential>
void applyHouseholderToY(Workspace& ws, int c0, int len, const Essential& essential, double tau) {
  auto Ycols = ws.Y.middleCols(c0, len);
  if (kHaveSmallProducts && essential.innerStride() == 1) {
    smallApplyHouseholderOnTheRight(Ycols.data(), static_cast<int>(ws.Y.outerStride()), ws.n, len, essential.data(), tau);
  } else {
    Ycols.applyHouseholderOnTheRight(essential, tau, ws.hh_work.data());
  }
}

bool addsRank(double rho, double row_norm, double threshold) {
  return rho > threshold * std::max(1.0, row_norm);
}

/// Folds a dependent row x (entries 0..r-1 in the block's columns) into the
/// lower-triangular L by Givens rotations from the last column to the first;
/// x ends at zero (an N row) and W's columns are rotated alike (A = W H), and
/// so are the entries of t = W^T r when given.
///
/// Rotation p mixes L's row p with x. L is column-major, so its rows are strided
/// and row by row the loop is scalar. Rows come in groups of a packet's width:
/// the group's rotations are found one after the other on its own columns, then
/// applied to the columns on its left a packet's width at a time, as a square
/// block of L loaded by columns and transposed in registers into row segments
/// (same arithmetic on each entry, in the same order).
// GCC warns that a SIMD type's attributes are dropped as a template argument (PacketBlock's
// Packet8d, as inside Eigen itself); the layout is the type's, nothing is lost.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
void foldDependentRow(Block& B, RowRef x, int wcol, int m, double* t = nullptr) {
  namespace ei = Eigen::internal;
  using Packet = ei::packet_traits<double>::type;
  constexpr int N = ei::packet_traits<double>::size;
  double* L = B.L.data();
  const Eigen::Index ld = B.L.outerStride();
  double* xd = x.data();
  B.w_identity = false;
  auto rotateW = [&](int p, double c, double s) {
    rotate(B.W.col(p).head(m), B.W.col(wcol).head(m), c, s);
    if (t) {
      const double tp = t[p], tw = t[wcol];
      t[p] = c * tp + s * tw;
      t[wcol] = -s * tp + c * tw;
    }
  };
  int p = B.r - 1;
  if constexpr (N > 1) {
    // A group needs at least a packet's width of columns on its left.
    while (x.innerStride() == 1 && p + 1 >= 2 * N) {
      const int lo = p - N + 1;
      double cs[N], sn[N];
      for (int q = p; q >= lo; --q) {
        const double b = xd[q];
        cs[q - lo] = 1.0;
        sn[q - lo] = 0.0;
        if (b == 0.0) continue;
        const double a = L[q + q * ld];
        const auto [c, s, rho] = planeRotation(a, b);
        cs[q - lo] = c;
        sn[q - lo] = s;
        for (int j = lo; j <= q; ++j) {
          const double lj = L[q + j * ld], xj = xd[j];
          L[q + j * ld] = c * lj + s * xj;
          xd[j] = -s * lj + c * xj;
        }
        rotateW(q, c, s);
      }
      int j = 0;
      for (; j + N <= lo; j += N) {
        ei::PacketBlock<Packet, N> blk;
        for (int k = 0; k < N; ++k) blk.packet[k] = ei::ploadu<Packet>(L + lo + (j + k) * ld);
        ei::ptranspose(blk);  // blk.packet[i]: row lo + i, columns j .. j + N - 1
        Packet xv = ei::ploadu<Packet>(xd + j);
        for (int i = N - 1; i >= 0; --i) {
          const Packet c = ei::pset1<Packet>(cs[i]), s = ei::pset1<Packet>(sn[i]);
          const Packet l = blk.packet[i];
          blk.packet[i] = ei::padd(ei::pmul(c, l), ei::pmul(s, xv));
          xv = ei::psub(ei::pmul(c, xv), ei::pmul(s, l));
        }
        ei::ptranspose(blk);
        for (int k = 0; k < N; ++k) ei::pstoreu(L + lo + (j + k) * ld, blk.packet[k]);
        ei::pstoreu(xd + j, xv);
      }
      for (; j < lo; ++j) {
        double xj = xd[j];
        for (int i = N - 1; i >= 0; --i) {
          const double l = L[lo + i + j * ld];
          L[lo + i + j * ld] = cs[i] * l + sn[i] * xj;
          xj = -sn[i] * l + cs[i] * xj;
        }
        xd[j] = xj;
      }
      p = lo - 1;
    }
  }
  for (; p >= 0; --p) {
    const double b = x[p];
    if (b == 0.0) continue;
    const double a = B.L(p, p);
    const auto [c, s, rho] = planeRotation(a, b);
    rotate(B.L.row(p).head(p + 1), x.head(p + 1), c, s);
    rotateW(p, c, s);
  }
}
#pragma GCC diagnostic pop

/// Folds all the dependent rows (ws.nrows, their entries 0..r-1 in ws.D) into
/// L at once: for each column p, from the last, one Householder reflection from
/// the left on [L row p; the dependent rows] zeroes their entries in column p.
/// Same result as foldDependentRow row by row, but on contiguous columns.
void foldDependentRows(Workspace& ws, Block& B, int m) {
  B.w_identity = false;
  const int r = B.r;
  const int nn = static_cast<int>(ws.nrows.size());
  auto X = ws.hX.topLeftCorner(nn + 1, r);  // row 0: the L row being reduced
  for (int q = 0; q < nn; ++q) X.row(q + 1) = ws.D.row(ws.nrows[q]).head(r);
  auto v = ws.hh_essential.head(nn + 1);
  auto tmp = ws.scratch_n.head(r);
  auto wtmp = ws.res.head(m);
  for (int p = r - 1; p >= 0; --p) {
    if (X.col(p).tail(nn).squaredNorm() == 0.0) continue;
    X.row(0).head(p + 1) = B.L.row(p).head(p + 1);
    double tau = 0, beta = 0;
    auto essential = v.tail(nn);
    X.col(p).makeHouseholder(essential, tau, beta);
    v[0] = 1.0;
    // [L_p; X] <- H [L_p; X] on columns 0..p-1; column p becomes (beta, 0, ...).
    if (p > 0) {
      tmp.head(p).noalias() = X.leftCols(p).transpose() * v;
      X.leftCols(p).noalias() -= (tau * v) * tmp.head(p).transpose();
    }
    X(0, p) = beta;
    X.col(p).tail(nn).setZero();
    B.L.row(p).head(p + 1) = X.row(0).head(p + 1);
    // A = W H: the same reflection on W's columns (p, r..r+nn-1).
    wtmp.noalias() = B.W.col(p).head(m) + B.W.block(0, r, m, nn) * essential;
    B.W.col(p).head(m) -= tau * wtmp;
    B.W.block(0, r, m, nn).noalias() -= (tau * wtmp) * essential.transpose();
  }
}

/// Blocked reduction (factorize): from this many rows and free columns on, the
/// rows below a panel of kPanelRows rows receive the panel's reflections at once.
constexpr int kBlockedFrom = 64;
constexpr int kPanelRows = 32;

/// Rows first..m-1 of D <- D (H_r0 ... H_{r1-1}) on columns [r0, nf): the reflections
/// found in a panel, as one compact-WY product.
void applyPanelReflections(Workspace& ws, Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> D,
                           int first, int m, int r0, int r1, int nf) {
  const int k = r1 - r0;
  if (k == 0 || first >= m) return;
  auto V = ws.hV.block(r0, r0, nf - r0, k);  // zero above each vector's pivot
  auto T = ws.hT.topLeftCorner(k, k);  // scratch: the block's T is formed after the loop
  blockReflectorFactor(V, ws.htau.data() + r0, k, T);
  // hX: free until the dependent rows are folded, after the reduction.
  applyBlockReflectorByProducts(D.block(first, r0, m - first, nf - r0), V, T, ws.hX.block(0, 0, m - first, k),
                                ws.hX.block(0, k, m - first, k));
}

/// A block with at least as many rows as free columns (m >= nf, full rank)
/// takes every free column, so its columns of Y need not be chosen: any
/// orthonormal basis of them will do. From this many free columns on (and
/// m <= n, the size of the reflection buffers), such a block is decomposed by
/// a QR factorisation of its coordinates from the left, D = Q [R; 0], with Y's
/// free columns only reversed: Y' = Y K (K the reversal), L = K R K (lower
/// triangular), W = Q with its first nf columns reversed, so that
/// A Y' = D K = W [L; 0]. The row-wise reduction instead applies nf
/// reflections to Y's n rows and folds the m - nf dependent rows into L: for
/// the 200-row level of hqp-bench's scale-200 case (nf = 173, 27 dependent
/// rows) those two took 542 and 355 us of the 1717 that its factorisation took
/// (timers in a copy of the solver); forming W here costs about 4 m^2 nf
/// flops (products of panels of kLeftQrPanel reflections). Whole solves, one core: scale-200 4.60 -> 4.21-4.33 ms,
/// scale-100 647 -> 587 us, scale-50 (nf = 28) 114.6 -> 99.1 us; from 8 free
/// columns on, the humanoid cold case was no faster (blocks of a few rows).
constexpr int kLeftQrFrom = 16;
/// Panel width of the left QR (reflections found column by column, then
/// applied to the rest by products). Measured 2026-12-22 (alternated, one
/// core): 24 against 32: scale-200 3.80-3.81 -> 3.68-3.75 ms, scale-100
/// 533-546 -> 528-533 us, scale-50 unchanged; 16, 20 and 48 were slower on
/// scale-200 (48 on scale-100 too).
constexpr int kLeftQrPanel = 24;
/// Whether factorize tries the left QR on a block of m rows and nf free columns.
bool leftQrCandidate(const Workspace& ws, int m, int nf, bool drop_dependent) {
  return !drop_dependent && nf >= kLeftQrFrom && m >= nf && m <= ws.n;
}

/// The left QR of the block's coordinates (ws.D, m x nf; with x_ready, already
/// in ws.hX, column-major). Returns false, with the block and Y untouched (and
/// ws.D too; ws.hX is overwritten), when a pivot is not clearly above the rank
/// threshold.
bool factorizeByLeftQr(Workspace& ws, Block& B, int m, int nf, double threshold, bool x_ready = false) {
  double max_norm = 0.0;
  for (int i = 0; i < m; ++i) max_norm = std::max(max_norm, ws.rows[B.rows[i]].norm);
  const double safe = kLeftQrPivotMargin * threshold * std::max(1.0, max_norm);
  auto X = ws.hX.topLeftCorner(m, nf);  // column-major, reduced in place (R above the diagonal)
  if (!x_ready) X = ws.D.topLeftCorner(m, nf);
  auto V = ws.hV.topLeftCorner(m, nf);  // the reflections' vectors, unit lower trapezoidal
  double* tau = ws.htau.data();
  for (int j0 = 0; j0 < nf; j0 += kLeftQrPanel) {
    const int pe = std::min(nf, j0 + kLeftQrPanel);
    for (int j = j0; j < pe; ++j) {
      auto col = X.col(j).segment(j, m - j);
      double t = 0, beta = 0;
      col.makeHouseholderInPlace(t, beta);
      if (!(std::abs(beta) > safe)) return false;
      tau[j] = t;
      auto v = V.col(j);
      v.head(j).setZero();
      v[j] = 1.0;
      v.tail(m - j - 1) = col.tail(m - j - 1);
      X(j, j) = beta;
      if (j + 1 < pe) {  // the panel's later columns
        auto Xp = X.block(j, j + 1, m - j, pe - j - 1);
        auto w = ws.scratch_n.head(pe - j - 1);
        w.noalias() = Xp.transpose() * v.tail(m - j);
        Xp.noalias() -= (t * v.tail(m - j)) * w.transpose();
      }
    }
    // The panel's compact-WY factor, kept (diagonal block of hT) for forming W below.
    const int k = pe - j0;
    auto Vp = V.block(j0, j0, m - j0, k);
    auto Tp = ws.hT.block(j0, j0, k, k);
    blockReflectorFactor(Vp, tau + j0, k, Tp);
    if (pe < nf)  // the columns after the panel: X <- H^T X, i.e. X^T <- X^T H (H = I - Vp Tp Vp^T)
      applyBlockReflectorByProducts(X.block(j0, pe, m - j0, nf - pe).transpose(), Vp, Tp,
                                    ws.hXV.topLeftCorner(nf - pe, k), ws.hXVT.topLeftCorner(nf - pe, k));
  }
  // W = Q = H_0 ... H_{nf-1}, accumulated from the last panel to the first (as
  // LAPACK's orgqr): once the panels from j0 on are applied, Q differs from I
  // only in rows and columns [j0, m), so the panel at j0 (k reflections) costs
  // about 4 k (m - j0)^2 flops.
  // Forming the whole T and then I - V T V^T instead took 207 + 284 us for
  // scale-200's 200-row level (nf = 173; timers in a copy of the solver).
  auto W = B.W.topLeftCorner(m, m);
  W.setIdentity();
  B.w_identity = false;  // Q below
  for (int j0 = ((nf - 1) / kLeftQrPanel) * kLeftQrPanel; j0 >= 0; j0 -= kLeftQrPanel) {
    const int k = std::min(nf, j0 + kLeftQrPanel) - j0;
    const int mm = m - j0;
    auto Vp = V.block(j0, j0, mm, k);
    auto Tp = ws.hT.block(j0, j0, k, k);
    auto Q = W.bottomRightCorner(mm, mm);
    // Q <- (I - Vp Tp Vp^T) Q, through S^T = Q^T Vp Tp^T (mm x k). Q's first k
    // columns are still the identity's, and so is all of Q for the last panel.
    auto QtV = ws.hXV.topLeftCorner(mm, k);
    auto St = ws.hXVT.topLeftCorner(mm, k);
    if (j0 + k == nf) {
      QtV = Vp;
    } else {
      QtV.topRows(k) = Vp.topRows(k);
      QtV.bottomRows(mm - k).noalias() = Q.bottomRightCorner(mm - k, mm - k).transpose() * Vp.bottomRows(mm - k);
    }
    St.noalias() = QtV * Tp.transpose().triangularView<Eigen::Lower>();
    Q.noalias() -= Vp * St.transpose();
  }
  for (int i = 0; i < nf / 2; ++i) W.col(i).swap(W.col(nf - 1 - i));
  // L(i, j) = X(nf-1-i, nf-1-j), i >= j: column j of L is column nf-1-j of R, reversed.
  for (int j = 0; j < nf; ++j) B.L.col(j).segment(j, nf - j) = X.col(nf - 1 - j).head(nf - j).reverse();
  for (int i = 0; i < nf / 2; ++i) {
    const int a = B.c0 + i, b = B.c0 + nf - 1 - i;
    if (ws.y_permutation) ws.swapBasisColumns(a, b);
    else ws.Y.col(a).swap(ws.Y.col(b));
  }
  B.r = nf;
  ws.nrows.clear();
  return true;
}

/// Row-wise reduction of the block whose coordinates (m rows, nf columns
/// relative to Y column B.c0) are in ws.D. The reflections are applied to the
/// block's rows as they are found, and to Y's columns [c0, c0 + nf) at the end
/// as one compact-WY block. Fills B.r, B.L, B.W.
void factorize(Workspace& ws, Block& B, int m, int nf, double threshold, bool drop_dependent = false,
               bool try_left_qr = true) {
  if (try_left_qr && leftQrCandidate(ws, m, nf, drop_dependent) && factorizeByLeftQr(ws, B, m, nf, threshold)) return;
  auto D = ws.D.topLeftCorner(m, nf);
  int r = 0;
  ws.nrows.clear();
  // Each reflection is applied to the later rows of its panel at once (they
  // need it for their rank test) and to the rows below the panel by
  // applyPanelReflections: for the 200-row level of hqp-bench's scale-200 case
  // the row-by-row loop streamed the whole D once per reflection.
  const bool blocked = m >= kBlockedFrom && nf >= kBlockedFrom;
  int panel_end = blocked ? kPanelRows : m;
  int panel_r0 = 0;
  for (int i = 0; i < m; ++i) {
    if (i == panel_end) {
      applyPanelReflections(ws, D, i, m, panel_r0, r, nf);
      panel_r0 = r;
      panel_end = std::min(m, panel_end + kPanelRows);
    }
    const RowInfo& info = ws.rows[B.rows[i]];
    const double rho = r < nf ? D.row(i).segment(r, nf - r).norm() : 0.0;
    if (r < nf && addsRank(rho, info.norm, threshold)) {
      const int len = nf - r;
      double tau = 0, beta = 0;
      auto v = ws.hV.col(r).head(nf);
      v.head(r).setZero();
      v[r] = 1.0;
      auto essential = v.segment(r + 1, len - 1);
      D.row(i).segment(r, len).makeHouseholder(essential, tau, beta);
      ws.htau[r] = tau;
      // The later rows, each a contiguous row: x <- x (I - tau v v^T).
      for (int j = i + 1; j < panel_end; ++j) {
        auto x = D.row(j).segment(r, len);
        const double s = tau * (x[0] + x.tail(len - 1).dot(essential.transpose()));
        x[0] -= s;
        x.tail(len - 1).noalias() -= s * essential.transpose();
      }
      B.L.row(r).head(r) = D.row(i).head(r);
      B.L(r, r) = beta;
      ws.lrow_of[r] = i;
      ++r;
    } else {
      // Dependent on the rows above: its part beyond the current rank is below
      // the threshold and is dropped (it would not be rotated by later reflectors).
      if (r < nf) D.row(i).segment(r, nf - r).setZero();
      ws.nrows.push_back(i);
    }
  }
  B.r = r;
  if (r > 0) {
    auto V = ws.hV.topLeftCorner(nf, r);
    auto T = ws.hT.topLeftCorner(r, r);
    blockReflectorFactor(V, ws.htau.data(), r, T);
    ws.y_permutation = false;
    applyBlockReflectorOnTheRight(ws.Y.middleCols(B.c0, nf), V, T, ws.hXV.topLeftCorner(ws.n, r),
                                  ws.hXVT.topLeftCorner(ws.n, r));
  }
  if (drop_dependent && !ws.nrows.empty()) {
    // Keep the L rows only (lrow_of is increasing, so the copy is in place).
    for (int q : ws.nrows) ws.rows[B.rows[q]].block = -1;
    for (int p = 0; p < r; ++p) B.rows[p] = B.rows[ws.lrow_of[p]];
    B.rows.resize(r);
    B.W.topLeftCorner(r, r).setIdentity();
    B.w_identity = true;
    return;
  }
  auto W = B.W.topLeftCorner(m, m);
  W.setZero();
  for (int p = 0; p < r; ++p) W(ws.lrow_of[p], p) = 1.0;
  const int nn = static_cast<int>(ws.nrows.size());
  for (int q = 0; q < nn; ++q) W(ws.nrows[q], r + q) = 1.0;
  B.w_identity = nn == 0;  // every row an L row, in order (lrow_of[p] = p); else folded below
  if (nn < 3 || r == 0) {
    for (int q = 0; q < nn; ++q) foldDependentRow(B, D.row(ws.nrows[q]).head(r), r + q, m);
    return;
  }
  foldDependentRows(ws, B, m);
}

/// While Y is a permutation, a block of simple bounds on distinct variables
/// not fixed by earlier blocks is decomposed by moving each variable's column
/// to the block: the row's coordinates are coef * e_p, so L = diag(coef),
/// W = I, and Y stays a permutation. Returns false (nothing changed) otherwise.
bool buildBoundBlockBySwaps(Workspace& ws, Block& B, int c0) {
  const int m = B.m();
  if (!ws.y_permutation || m > ws.n - c0) return false;
  for (int i = 0; i < m; ++i) {
    const RowInfo& r = ws.rows[B.rows[i]];
    if (r.bound_var < 0 || ws.col_of_var[r.bound_var] < c0) return false;
    ws.seen[r.bound_var] = 0;
  }
  for (int i = 0; i < m; ++i) {
    char& s = ws.seen[ws.rows[B.rows[i]].bound_var];
    if (s) return false;  // two bounds on one variable: one is dependent
    s = 1;
  }
  for (int i = 0; i < m; ++i) {
    const RowInfo& r = ws.rows[B.rows[i]];
    ws.swapBasisColumns(ws.col_of_var[r.bound_var], c0 + i);
    B.L.row(i).head(i).setZero();
    B.L(i, i) = r.bound_coef;
  }
  B.r = m;
  B.W.topLeftCorner(m, m).setIdentity();
  B.w_identity = true;
  return true;
}

}  // namespace

void buildBlock(Workspace& ws, int b, int c0, double threshold, bool drop_dependent) {
  Block& B = ws.blocks[b];
  B.c0 = c0;
  B.r = 0;
  B.w_identity = true;  // W of no row; each path below sets it for its W
  const bool own = (b % 2 == 1) && b < 2 * ws.levels;
  B.identity = own && ws.identity_coef[b / 2] != 0.0 && B.m() == ws.n;
  if (B.identity) {
    B.r = ws.n - c0;
    return;
  }
  const int m = B.m();
  const int nf = ws.n - c0;
  if (m == 0) return;
  if (buildBoundBlockBySwaps(ws, B, c0)) return;
  // Rows that are a whole slice of one level's dense rows: one matrix product.
  const RowInfo& first = ws.rows[B.rows[0]];
  bool slice = first.bound_var < 0 && !ws.y_permutation;
  for (int i = 1; slice && i < m; ++i)
    slice = B.rows[i] == B.rows[0] + i && ws.rows[B.rows[i]].level == first.level && ws.rows[B.rows[i]].bound_var < 0;
  if (slice && m > 1) {
    // The left QR reads the coordinates column by column: they are written
    // there directly (a transposing copy of D less), D only if it fails.
    const auto rows = ws.A.middleRows(B.rows[0], m);
    if (leftQrCandidate(ws, m, nf, drop_dependent)) {
      ws.hX.topLeftCorner(m, nf).noalias() = rows * ws.Y.rightCols(nf);
      if (factorizeByLeftQr(ws, B, m, nf, threshold, /*x_ready=*/true)) return;
    }
    if (kHaveSmallProducts && m <= kSmallRowsTimesColumnsUpTo) {
      smallRowsTimesColumns(rows.data(), static_cast<int>(ws.A.outerStride()), m, ws.n,
                            ws.Y.data() + static_cast<Eigen::Index>(c0) * ws.Y.outerStride(),
                            static_cast<int>(ws.Y.outerStride()), nf, ws.D.data(), static_cast<int>(ws.D.outerStride()));
    } else {
      ws.D.topLeftCorner(m, nf).noalias() = rows * ws.Y.rightCols(nf);
    }
    factorize(ws, B, m, nf, threshold, drop_dependent, /*try_left_qr=*/false);
    return;
  }
  for (int i = 0; i < m; ++i) ws.rowCoordinates(B.rows[i], c0, ws.D.row(i).head(nf));
  factorize(ws, B, m, nf, threshold, drop_dependent);
}

bool appendRow(Workspace& ws, int b, int g, double threshold, bool require_rank) {
  Block& B = ws.blocks[b];
  const int m = B.m();  // before insertion
  const int r = B.r;
  const int nf = ws.n - B.c0;
  auto x = ws.D.row(0).head(nf);
  ws.rowCoordinates(g, B.c0, x);
  const double rho = r < nf ? x.segment(r, nf - r).norm() : 0.0;
  const bool independent = r < nf && addsRank(rho, ws.rows[g].norm, threshold);
  if (require_rank && !independent) return false;
  const bool w_was_identity = m == 0 || B.w_identity;
  B.rows.push_back(g);
  auto W = B.W.topLeftCorner(m + 1, m + 1);
  W.row(m).setZero();
  W.col(m).setZero();
  if (independent) {
    const int bound_var = ws.rows[g].bound_var;
    if (ws.y_permutation && bound_var >= 0) {
      // x = coef e_p with p >= r: a column swap brings it to e_r (Y stays a permutation).
      ws.swapBasisColumns(ws.col_of_var[bound_var], B.c0 + r);
      B.L.row(r).head(r).setZero();
      B.L(r, r) = ws.rows[g].bound_coef;
    } else {
      const int len = nf - r;
      double tau = 0, beta = 0;
      auto essential = ws.hh_essential.head(len - 1);
      x.segment(r, len).makeHouseholder(essential, tau, beta);
      ws.y_permutation = false;
      applyHouseholderToY(ws, B.c0 + r, len, essential, tau);
      B.L.row(r).head(r) = x.head(r);
      B.L(r, r) = beta;
    }
    // The new L row takes W column r; the N columns shift right by one.
    for (int j = m - 1; j >= r; --j) W.col(j + 1) = W.col(j);
    W.col(r).setZero();
    W(m, r) = 1.0;
    B.r = r + 1;
    B.w_identity = w_was_identity && m == r;  // no N column shifted
  } else {
    if (r < nf) x.segment(r, nf - r).setZero();
    W(m, m) = 1.0;
    foldDependentRow(B, x.head(r), m, m + 1);
  }
  return true;
}

bool appendHardRow(Workspace& ws, int pre, int own, int g, double threshold, bool require_rank, bool* own_t_kept) {
  Block& P = ws.blocks[pre];
  Block& O = ws.blocks[own];
  const int n = ws.n;
  const int rp = P.r;
  const int c_own = P.c0 + rp;
  const int ro = O.r;
  if (O.identity || O.m() == 0 || ro == 0) {
    const bool added = appendRow(ws, pre, g, threshold, require_rank);
    O.c0 = blockEnd(ws, pre);
    if (O.identity) O.r = n - O.c0;
    return added;
  }
  const int nf = n - P.c0;
  auto x = ws.D.row(0).head(nf);
  ws.rowCoordinates(g, P.c0, x);
  if (!addsRank(x.segment(rp, nf - rp).norm(), ws.rows[g].norm, threshold)) {
    if (require_rank) return false;
    return appendRow(ws, pre, g, threshold);  // dependent: folded into pre, no column moves
  }
  const int cz = c_own + ro;  // first free column
  const int nz = n - cz;
  const int off = c_own - P.c0;  // position of own's first column in x
  ws.y_permutation = false;  // reflections and rotations of Y's columns below
  // (a) the part beyond own is gathered into column cz (own rows are zero there).
  if (nz > 1) {
    double tau = 0, beta = 0;
    auto essential = ws.hh_essential.head(nz - 1);
    x.segment(cz - P.c0, nz).makeHouseholder(essential, tau, beta);
    applyHouseholderToY(ws, cz, nz, essential, tau);
    x[cz - P.c0] = beta;
    x.segment(cz - P.c0 + 1, nz - 1).setZero();
  }
  // (b) Givens from the last column down to own's first one. Rotation j mixes
  // L's columns j - 1 and j (rows from j - 1 on: below them both are zero, L
  // gets one super-diagonal), and own then loses its first column: the
  // rotated column j is final at once and is written to its place after that
  // shift, j - 1, while the rotated column j - 1 travels to the next rotation
  // in a buffer. One pass over L instead of the rotations, a shift of its
  // columns and a clearing of its upper triangle (those two took 98 and 53 us
  // of scale-200's solve; timers in a copy of the solver). Only L's lower
  // triangle is maintained.
  const int last = nz > 0 ? ro : ro - 1;
  auto travel = ws.scratch_n.head(ro);  // the rotated column j, rows >= j
  if (last < ro) travel[last] = O.L(last, last);  // nz == 0: L's last column; else the free column (zero)
  for (int j = last; j >= 1; --j) {
    const double a = x[off + j - 1], b = x[off + j];
    double c = 1.0, s = 0.0;
    if (b != 0.0) {
      const PlaneRotation g = planeRotation(a, b);
      c = g.c;
      s = g.s;
      x[off + j - 1] = g.rho;
      x[off + j] = 0.0;
      rotate(ws.Y.col(c_own + j - 1), ws.Y.col(c_own + j), c, s);
    }
    travel[j - 1] = 0.0;
    double* lcol = O.L.col(j - 1).data();
    for (int i = j - 1; i < ro; ++i) {
      const double lj1 = lcol[i], lj = travel[i];
      travel[i] = c * lj1 + s * lj;  // column j - 1, rotated
      lcol[i] = -s * lj1 + c * lj;   // column j, rotated, in its shifted place
    }
  }
  // The hard row takes column c_own in pre.
  {
    const int m = P.m();
    P.w_identity = (m == 0 || P.w_identity) && m == rp;  // no N column shifted
    P.rows.push_back(g);
    auto W = P.W.topLeftCorner(m + 1, m + 1);
    W.row(m).setZero();
    W.col(m).setZero();
    for (int j = m - 1; j >= rp; --j) W.col(j + 1) = W.col(j);
    W.col(rp).setZero();
    W(m, rp) = 1.0;
    P.L.row(rp).head(rp + 1) = x.head(rp + 1);
    P.r = rp + 1;
  }
  // Own has lost its first column (its L columns are shifted above).
  O.c0 = c_own + 1;
  if (nz == 0) {
    // No free column was left: own's last L row has become dependent.
    O.r = ro - 1;
    auto xr = ws.D.row(1).head(ro - 1);
    xr = O.L.row(ro - 1).head(ro - 1);
    foldDependentRow(O, xr, ro - 1, O.m(), own_t_kept ? ws.own_t.data() : nullptr);
  }
  // ||L row p|| <= ||A_own||_F (W and Y orthogonal): a pivot above the threshold
  // for that bound needs no row norm (a strided row of the column-major L).
  double frob2 = 0.0;
  for (int row : O.rows) frob2 += ws.rows[row].norm * ws.rows[row].norm;
  const double sure = threshold * std::max(1.0, std::sqrt(frob2));
  for (int p = 0; p < O.r; ++p) {
    if (std::abs(O.L(p, p)) > sure) continue;
    if (!addsRank(std::abs(O.L(p, p)), O.L.row(p).head(p + 1).norm(), threshold)) {
      buildBlock(ws, own, O.c0, threshold);  // own lost rank elsewhere: refactorise it
      if (own_t_kept) *own_t_kept = false;
      return true;
    }
  }
  return true;
}

namespace {

/// Plane rotations of L's columns p, p + 1 (and of Y's) for p = first .. nl - 1 clear the
/// super-diagonal of L's first nl rows, top-down; L's column nl (the last, with m == r) ends
/// orthogonal to every row: it is freed.
void clearSuperDiagonal(Workspace& ws, Block& B, int first, int nl) {
  const int r = B.r;
  for (int p = first; p < nl && p + 1 < r; ++p) {
    const double a = B.L(p, p), e = B.L(p, p + 1);
    if (e == 0.0) continue;
    const auto [c, s, rho] = planeRotation(a, e);
    rotate(B.L.col(p).segment(p, nl - p), B.L.col(p + 1).segment(p, nl - p), c, s);
    B.L(p, p + 1) = 0.0;  // exactly
    ws.y_permutation = false;
    rotate(ws.Y.col(B.c0 + p), ws.Y.col(B.c0 + p + 1), c, s);
  }
}

/// deleteRowByRotations for a block whose W is the identity and has no dependent row (m == r):
/// row pos of A_b Y is L's row pos, so dropping it leaves L's later rows one place up, each with
/// one entry beyond the diagonal, and W the identity of the rows left (its leading part). The
/// general path would move W's row pos to the last column by m - pos rotations that only swap
/// columns (and flip signs): W would end a signed identity, no longer skipped in the products.
bool deleteRowOfIdentityW(Workspace& ws, Block& B, int pos, double threshold) {
  const int r = B.r;
  for (int j = 0; j < r; ++j) {
    // Rows pos + 1 .. r - 1 move up; row i keeps its entries in columns 0 .. i (its lower part).
    double* col = B.L.col(j).data();
    for (int i = std::max(pos, j - 1); i + 1 < r; ++i) col[i] = col[i + 1];
  }
  B.rows.erase(B.rows.begin() + pos);
  const int nl = r - 1;
  clearSuperDiagonal(ws, B, pos, nl);  // rows above pos have no entry beyond their diagonal
  B.r = nl;
  // Rows above pos and their pivots are unchanged.
  for (int p = pos; p < nl; ++p)
    if (!addsRank(std::abs(B.L(p, p)), B.L.row(p).head(p + 1).norm(), threshold)) return false;
  return true;
}

/// Row deletion by plane rotations (Golub & Van Loan, Sec. 12.5.3, mirrored
/// for a lower-triangular L): rotations of W's columns concentrate W's row
/// `pos` on one column, the same rotations of H's rows leave L lower
/// Hessenberg; the row and that column are dropped, and rotations of L's (and
/// Y's) columns make L lower triangular again. O(m^2 + (n + r) r) instead of a
/// refactorisation. Returns false after the deletion when a pivot fell below
/// the rank threshold (the caller then refactorises the block).
bool deleteRowByRotations(Workspace& ws, Block& B, int pos, double threshold) {
  const int m = B.m(), r = B.r;
  if (B.w_identity && m == r) return deleteRowOfIdentityW(ws, B, pos, threshold);
  B.w_identity = false;
  auto W = B.W.topLeftCorner(m, m);
  // 1. W's row over the N columns gathered into column r (H's N rows are zero
  //    in the block's columns: no fill).
  for (int j = m - 1; j > r; --j) {
    const double a = W(pos, j - 1), e = W(pos, j);
    if (e == 0.0) continue;
    const PlaneRotation g = planeRotation(a, e);
    rotate(W.col(j - 1), W.col(j), g.c, g.s);
  }
  // 2. Top-down over the L columns: W(pos, p) is moved into column p + 1; H's
  //    rows p and p + 1 mix (row p gains an entry in column p + 1).
  const int last = m > r ? r : r - 1;  // W's column that ends as the deleted row
  for (int p = 0; p < last; ++p) {
    B.L(p, p + 1) = 0.0;  // the strict upper part is not maintained
    const double e = W(pos, p), a = W(pos, p + 1);
    if (e == 0.0) continue;
    const auto [c, s, rho] = planeRotation(a, e);
    // col_p <- c col_p - s col_{p+1}; col_{p+1} <- s col_p + c col_{p+1}
    rotate(W.col(p), W.col(p + 1), c, -s);
    if (p + 1 < r) {
      rotate(B.L.row(p).head(p + 2), B.L.row(p + 1).head(p + 2), c, -s);
    } else {
      B.L.row(p).head(p + 1) *= c;  // row p + 1 is an N row: zero in these columns
    }
  }
  // 3. W(pos, :) = +-e_last, so W(:, last) = +-e_pos: drop both.
  for (int j = last; j + 1 < m; ++j) W.col(j) = W.col(j + 1);
  for (int i = pos; i + 1 < m; ++i) B.W.row(i).head(m - 1) = B.W.row(i + 1).head(m - 1);
  B.rows.erase(B.rows.begin() + pos);
  const int nl = m > r ? r : r - 1;  // L rows left (the deleted one was L row r - 1 when m == r)
  // 4. Column rotations clear the super-diagonal, top-down; with m == r the
  //    last column ends orthogonal to every row: it is freed.
  clearSuperDiagonal(ws, B, 0, nl);
  B.r = nl;
  for (int p = 0; p < nl; ++p)
    if (!addsRank(std::abs(B.L(p, p)), B.L.row(p).head(p + 1).norm(), threshold)) return false;
  return true;
}

/// Refactorises block B inside its first r_columns columns from its current
/// rows (coordinates W L), after a rank loss.
void refactorizeInPlace(Workspace& ws, Block& B, int r_columns, double threshold) {
  const int m = B.m();
  const int r = B.r;
  for (int i = 0; i < m; ++i) {
    ws.D.row(i).head(r_columns).setZero();
    if (r > 0)
      ws.D.row(i).head(r).noalias() = B.W.row(i).head(r) * B.L.topLeftCorner(r, r).triangularView<Eigen::Lower>();
  }
  if (m == 0) {
    B.r = 0;
    return;
  }
  factorize(ws, B, m, r_columns, threshold);
}

}  // namespace

void removeRow(Workspace& ws, int b, int pos, double threshold) {
  Block& B = ws.blocks[b];
  const int m = B.m();
  const int r = B.r;
  if (m - 1 == 0 || r == 0) {
    B.rows.erase(B.rows.begin() + pos);
    B.r = 0;
    if (m - 1 > 0) B.W.topLeftCorner(m - 1, m - 1).setIdentity();
    B.w_identity = true;
    return;
  }
  if (deleteRowByRotations(ws, B, pos, threshold)) return;
  refactorizeInPlace(ws, B, r, threshold);  // a pivot vanished: rank decided again
}

void passFreedColumn(Workspace& ws, int b, int last, double threshold) {
  int f = blockEnd(ws, b);  // the freed column, in front of block b + 1
  Eigen::VectorXd& yf = ws.scratch_n;  // size n
  for (int bb = b + 1; bb <= last; ++bb) {
    Block& B = ws.blocks[bb];
    if (B.identity) {  // owns every remaining column
      B.c0 = f;
      B.r = ws.n - f;
      return;
    }
    const int m = B.m(), r = B.r;
    B.c0 = f;
    if (m == 0) continue;
    // Coordinates of the block's rows in column f, in the row space of W:
    // H_b gains the column [x_L; x_N] in front of its own columns.
    yf = ws.Y.col(f);
    auto xw = ws.lam_rows.head(m);
    auto x = ws.res.head(m);
    ws.rowProducts(B.rows, m, yf, x);
    double max_norm = 0.0;
    for (int i = 0; i < m; ++i) max_norm = std::max(max_norm, ws.rows[B.rows[i]].norm);
    if (B.w_identity) xw = x;
    else columnDots(B.W.topLeftCorner(m, m), x, xw);
    const int mn = m - r;
    if (mn > 0 && addsRank(xw.tail(mn).norm(), max_norm, threshold)) {
      // A dependent row reaches into f: a reflection on the N rows (W's N
      // columns) gathers x_N into one row, which becomes the first L row with
      // f as the block's first column: [[beta, 0], [x_L, L]] is lower triangular.
      double tau = 0, beta = 0;
      auto essential = ws.hh_essential.head(mn - 1);
      xw.tail(mn).makeHouseholder(essential, tau, beta);
      B.W.block(0, r, m, mn).applyHouseholderOnTheRight(essential, tau, ws.hh_work.data());
      B.w_identity = false;
      auto tmp = ws.hh_work.head(m);
      tmp = B.W.col(r).head(m);
      for (int j = r; j > 0; --j) B.W.col(j).head(m) = B.W.col(j - 1).head(m);
      B.W.col(0).head(m) = tmp;
      // L moves one row down and one column right (its lower triangle, column
      // by column from the last: contiguous copies), x_L fills column 0.
      for (int j = r; j >= 1; --j) B.L.col(j).segment(j, r - j + 1) = B.L.col(j - 1).segment(j - 1, r - j + 1);
      B.L.col(0).segment(1, r) = xw.head(r);
      B.L(0, 0) = beta;
      B.r = r + 1;
      return;  // the later blocks keep their columns
    }
    // The block does not need f (x_N below the rank threshold is dropped, as
    // in factorize): plane rotations move f to the block's right end, zeroing
    // x_L while L stays lower triangular (column j mixes only with f, whose
    // entries above row j are already zero).
    auto xl = xw.head(r);
    for (int j = 0; j < r; ++j) {
      const double a = B.L(j, j), e = xl[j];
      const double rho = e == 0.0 ? 1.0 : planeNorm(a, e);
      const double c = e == 0.0 ? 1.0 : a / rho, s = e == 0.0 ? 0.0 : e / rho;
      rotate(B.L.col(j).segment(j, r - j), xl.segment(j, r - j), c, s);
      ws.y_permutation = false;
      // Physical columns: f + j holds f, f + j + 1 holds the block's column j.
      double* yfree = ws.Y.col(f + j).data();
      double* ycol = ws.Y.col(f + j + 1).data();
      for (int i = 0; i < ws.n; ++i) {
        const double yb = ycol[i], yz = yfree[i];
        yfree[i] = c * yb + s * yz;
        ycol[i] = -s * yb + c * yz;
      }
    }
    f += r;
  }
  // No block took it: f joins the free columns (the last block ends at f).
}

void rebuildBlocks(Workspace& ws, int first, int last, double threshold) {
  int c0 = first == 0 ? 0 : blockEnd(ws, first - 1);
  for (int b = first; b <= last; ++b) {
    buildBlock(ws, b, c0, threshold);
    c0 = blockEnd(ws, b);
  }
}

}  // namespace hqp::detail

namespace hqp::detail {
double decompositionError(const Workspace& ws, int last) {
  const int n = ws.n;
  double err = (ws.Y.transpose() * ws.Y - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff();
  Eigen::RowVectorXd coords(n);
  for (int b = 0; b <= last; ++b) {
    const Block& B = ws.blocks[b];
    const int nf = n - B.c0;
    if (B.identity) {
      if (B.r != nf) err = std::max(err, 1.0);
      continue;
    }
    for (int i = 0; i < B.m() && nf > 0; ++i) {  // (no column left: nothing to compare)
      ws.rowCoordinates(B.rows[i], B.c0, coords.head(nf));
      Eigen::RowVectorXd expect = Eigen::RowVectorXd::Zero(nf);
      if (B.r > 0)
        expect.head(B.r) = B.W.row(i).head(B.r) * B.L.topLeftCorner(B.r, B.r).triangularView<Eigen::Lower>();
      err = std::max(err, (coords.head(nf) - expect).cwiseAbs().maxCoeff() / std::max(1.0, ws.rows[B.rows[i]].norm));
    }
    if (b > 0 && B.c0 != blockEnd(ws, b - 1)) err = std::max(err, 1.0);
    // The products with W are skipped on this flag's word: it must be exact.
    if (B.w_identity && !B.W.topLeftCorner(B.m(), B.m()).isIdentity(0.0)) err = std::max(err, 1.0);
  }
  return err;
}
}  // namespace hqp::detail
