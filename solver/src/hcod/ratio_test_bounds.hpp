// The ratio test (paper Sec. VIII, eq. 35) over a level of simple bounds (joint limits), 8 rows
// at a time. Row by row, each bound costs two branches that no predictor learns (the side it
// moves towards, and whether it can beat the best step so far): on the humanoid stacks those
// were most of the ratio test's time. Here the 8 rows' steps are computed together (gathers of
// d and u at their variables, a division per lane) and the rows that may block are masked; the
// result is the scalar loop's: the first row, in row order, with the smallest step below the
// best one given. AVX-512 (F and VL) only; elsewhere (and under Bland's rule) the scalar loop runs.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "small_products.hpp"
#include "workspace.hpp"

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

namespace hqp::detail {

#if defined(__AVX512F__) && defined(__AVX512VL__)
inline constexpr bool kHaveBoundRatioTest = true;

/// The common end of both kernels: for the 8 rows from g whose lanes are set in `inactive`, with
/// a^T d = ad and a^T u = au: the rows that may block (moving: |ad| > 1e-12 ||a|| ||d||; not an
/// equality; towards a finite bound), their steps max((bound - au) / ad, 0), and the first row
/// with the smallest step below *best (the row loop's choice: a step >= 1 never beats *best <= 1).
inline void chooseBlockingRow(int g, __mmask8 inactive, __m512d ad, __m512d au, __m512d lb, __m512d ub, __m512d norm,
                              double dn, double* best, int* blocking, signed char* side) {
  const __m512d vinf = _mm512_set1_pd(std::numeric_limits<double>::infinity()), zero = _mm512_setzero_pd();
  __mmask8 may = _mm512_mask_cmp_pd_mask(
      inactive, _mm512_abs_pd(ad), _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(1e-12), norm), _mm512_set1_pd(dn)),
      _CMP_GT_OQ);
  may = _mm512_mask_cmp_pd_mask(may, lb, ub, _CMP_NEQ_OQ);
  const __mmask8 up = _mm512_cmp_pd_mask(ad, zero, _CMP_GT_OQ);
  const __m512d bound = _mm512_mask_blend_pd(up, lb, ub);
  may = _mm512_mask_cmp_pd_mask(may, _mm512_abs_pd(bound), vinf, _CMP_NEQ_OQ);
  if (!may) return;
  // max(slack / ad, 0) as std::max: 0 where the quotient is below 0.
  const __m512d q = _mm512_maskz_div_pd(may, _mm512_sub_pd(bound, au), ad);
  const __m512d t = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(q, zero, _CMP_LT_OQ), q, zero);
  const __m512d tm = _mm512_mask_blend_pd(may, vinf, t);
  const double lowest = _mm512_reduce_min_pd(tm);
  if (!(lowest < *best)) return;
  const unsigned hit = _mm512_cmp_pd_mask(tm, _mm512_set1_pd(lowest), _CMP_EQ_OQ);
  const int lane = __builtin_ctz(hit);
  *best = lowest;
  *blocking = g + lane;
  *side = ((up >> lane) & 1u) ? 1 : -1;
}

/// RowInfo::block of rows g .. g + 7 (lanes beyond `lanes` read as active): a gather with the
/// struct's stride; returns the lanes of inactive rows.
inline __mmask8 inactiveLanes(const Workspace& ws, int g, __mmask8 lanes) {
  static_assert(sizeof(RowInfo) % sizeof(std::int32_t) == 0, "RowInfo's stride in ints");
  constexpr int kStride = static_cast<int>(sizeof(RowInfo) / sizeof(std::int32_t));
  const __m256i lane_rows = _mm256_setr_epi32(0, kStride, 2 * kStride, 3 * kStride, 4 * kStride, 5 * kStride,
                                              6 * kStride, 7 * kStride);
  const std::int32_t* block0 = reinterpret_cast<const std::int32_t*>(
      reinterpret_cast<const char*>(ws.rows.data() + g) + offsetof(RowInfo, block));
  const __m256i block = _mm256_mmask_i32gather_epi32(_mm256_set1_epi32(0), lanes, lane_rows, block0, 4);
  return _mm256_mask_cmplt_epi32_mask(lanes, block, _mm256_setzero_si256());
}

/// Rows [first, end) of a level whose rows are all simple bounds (Workspace::bnd_*), inactive
/// ones only (RowInfo::block < 0), along d from u; dn = ||d||. Where a row's step t (clamped at
/// 0) is below *best, the first such row with the smallest t becomes *blocking, its step *best
/// and its side (+1: upper bound) *side. The same operations as ActiveSearch::ratioTest's loop
/// (where the compiler contracts a product and a difference into one FMA, in the loop or here,
/// the steps differ in their last bit).
inline void boundLevelRatioTest(const Workspace& ws, int first, int end, const double* d, const double* u, double dn,
                                double* best, int* blocking, signed char* side) {
  const __m512d zero = _mm512_setzero_pd();
  for (int g = first; g < end; g += 8) {
    const __mmask8 lanes = rowMask(end - g);
    const __mmask8 inactive = inactiveLanes(ws, g, lanes);
    if (!inactive) continue;
    const __m256i var = _mm256_maskz_loadu_epi32(lanes, ws.bnd_var.data() + g);
    const __m512d coef = _mm512_maskz_loadu_pd(lanes, ws.bnd_coef.data() + g);
    // Gathered for every lane of the packet, not only the inactive ones: the gathers then do
    // not wait for the gather of RowInfo::block (chooseBlockingRow masks the active lanes).
    const __m512d dv = _mm512_mask_i32gather_pd(zero, lanes, var, d, 8);
    const __m512d uv = _mm512_mask_i32gather_pd(zero, lanes, var, u, 8);
    chooseBlockingRow(g, inactive, _mm512_mul_pd(coef, dv), _mm512_mul_pd(coef, uv),
                      _mm512_maskz_loadu_pd(lanes, ws.bnd_lb.data() + g), _mm512_maskz_loadu_pd(lanes, ws.bnd_ub.data() + g),
                      _mm512_maskz_loadu_pd(lanes, ws.bnd_norm.data() + g), dn, best, blocking, side);
  }
}

/// The same over rows [first, end) of a level whose rows are all dense (Workspace::A), 8 rows
/// at a time: a^T d and a^T u of the 8 rows by eightDots (small_products.hpp), then the same
/// masks and choice as boundLevelRatioTest. Its products
/// add in another order than a dot per row (Eigen's): the steps may differ from the row loop's
/// in their last bits. Not inlined: inside ActiveSearch::ratioTest the 16 accumulators of
/// eightDots spilled (collision cold +0.7 us, twentieth session).
[[gnu::noinline]] inline void denseLevelRatioTest(const Workspace& ws, int first, int end, const double* d, const double* u, double dn,
                                double* best, int* blocking, signed char* side) {
  const int n = ws.n;
  const Eigen::Index ld = ws.A.outerStride();
  for (int g = first; g < end; g += 8) {
    const int count = end - g < 8 ? end - g : 8;  // rows in this packet
    const __mmask8 lanes = rowMask(count);
    const __mmask8 inactive = inactiveLanes(ws, g, lanes);
    if (!inactive) continue;
    // Always 8 rows (eightDots), those past the level's end read again from the packet's
    // first (their lanes are outside `inactive`).
    const double* a = ws.A.data() + static_cast<Eigen::Index>(g) * ld;
    const double* row[8];
    for (int q = 0; q < 8; ++q) row[q] = a + (q < count ? q : 0) * ld;
    const double* du[2] = {d, u};
    __m512d ad_au[2];
    eightDots<2>(du, row, n, ad_au);
    chooseBlockingRow(g, inactive, ad_au[0], ad_au[1], _mm512_maskz_loadu_pd(lanes, ws.bnd_lb.data() + g),
                      _mm512_maskz_loadu_pd(lanes, ws.bnd_ub.data() + g),
                      _mm512_maskz_loadu_pd(lanes, ws.bnd_norm.data() + g), dn, best, blocking, side);
  }
}
#else
inline constexpr bool kHaveBoundRatioTest = false;
inline void boundLevelRatioTest(const Workspace&, int, int, const double*, const double*, double, double*, int*,
                                signed char*) {}
inline void denseLevelRatioTest(const Workspace&, int, int, const double*, const double*, double, double*, int*,
                                signed char*) {}
#endif

}  // namespace hqp::detail
