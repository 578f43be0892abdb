#pragma once
// DiagonalQp3's row loops in SSE2, four rows a vector, for M a multiple of 4 on x86 hosts: the
// scaling and checking of the rows, and the slacks with the most-violated pick. The arithmetic
// is the scalar loops' operation for operation (sqrt and divide are correctly rounded in both),
// so the results are the same bit for bit; the scalar loops in diagonal_qp3_work.hpp and
// diagonal_qp3_impl.hpp stay for every other target (the Cortex-M4F). Included by
// diagonal_qp3_work.hpp only.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "dense_qp.hpp"

namespace fleet::planner::qp::diagonal_detail {

/// The 9 floats at a and b are the same bit for bit (H against the cached one).
inline bool same_bits9(const float* a, const float* b) {
#if defined(__SSE2__)
    const __m128i d0 = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a)),
                                     _mm_loadu_si128(reinterpret_cast<const __m128i*>(b)));
    const __m128i d1 = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a + 4)),
                                     _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + 4)));
    const __m128i d = _mm_or_si128(d0, d1);
    return _mm_movemask_epi8(_mm_cmpeq_epi32(d, _mm_setzero_si128())) == 0xffff &&
           std::memcmp(a + 8, b + 8, sizeof(float)) == 0;
#else
    return std::memcmp(a, b, 9 * sizeof(float)) == 0;
#endif
}

#if defined(__SSE2__)
template <int M>
constexpr bool kSseRows = M >= 4 && M % 4 == 0;

// A few vectors a loop: unrolled whole, at -O2 too (GCC unrolls nothing there by itself).
#define FLEET_DIAG_QP_SSE_UNROLL _Pragma("GCC unroll 8")

inline __m128 abs4(__m128 x) { return _mm_and_ps(x, _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff))); }

/// The scaled rows (see solve_diagonal): n = m / |m|, c = b / |m|, tol = kFeasTol |c|, il = 1 /
/// |m| with m = a / sqrt(h), zz = |n|^2 (as dot3 sums it), izz = 1 / zz; rows past `rows` get
/// n = 0, c = 0, tol = +inf (and zz = 0, izz = inf, never read). Returns true when a
/// used row holds NaN or inf, or overflowed (x * 0 is 0 for finite x only).
template <int M>
inline bool scale_rows4(const float* a0, const float* a1, const float* a2, const float* bp, int rows,
                        const float* inv_sqrt_h, float* n0, float* n1, float* n2, float* c, float* tol,
                        float* il, float* zz, float* izz) {
    const __m128 is0 = _mm_set1_ps(inv_sqrt_h[0]), is1 = _mm_set1_ps(inv_sqrt_h[1]),
                 is2 = _mm_set1_ps(inv_sqrt_h[2]);
    const __m128 tiny = _mm_set1_ps(std::numeric_limits<float>::min()), one = _mm_set1_ps(1.0f),
                 zero = _mm_setzero_ps(), feas = _mm_set1_ps(detail::kFeasTol),
                 inf = _mm_set1_ps(detail::kInf);
    const __m128i nrows = _mm_set1_epi32(rows);
    __m128 bad = zero;
    FLEET_DIAG_QP_SSE_UNROLL for (int i = 0; i < M; i += 4) {
        const __m128 keep = _mm_castsi128_ps(_mm_cmpgt_epi32(nrows, _mm_setr_epi32(i, i + 1, i + 2, i + 3)));
        const __m128 m0 = _mm_mul_ps(_mm_loadu_ps(a0 + i), is0), m1 = _mm_mul_ps(_mm_loadu_ps(a1 + i), is1),
                     m2 = _mm_mul_ps(_mm_loadu_ps(a2 + i), is2);
        const __m128 len2 = _mm_add_ps(
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(m0, m0), _mm_mul_ps(m1, m1)), _mm_mul_ps(m2, m2)), tiny);
        const __m128 l = _mm_div_ps(one, _mm_sqrt_ps(len2));
        const __m128 ci = _mm_mul_ps(_mm_loadu_ps(bp + i), l);
        bad = _mm_or_ps(bad, _mm_and_ps(keep, _mm_cmpneq_ps(_mm_mul_ps(_mm_add_ps(len2, ci), zero), zero)));
        _mm_store_ps(il + i, l);
        const __m128 u0 = _mm_and_ps(keep, _mm_mul_ps(m0, l)), u1 = _mm_and_ps(keep, _mm_mul_ps(m1, l)),
                     u2 = _mm_and_ps(keep, _mm_mul_ps(m2, l));
        _mm_store_ps(n0 + i, u0);
        _mm_store_ps(n1 + i, u1);
        _mm_store_ps(n2 + i, u2);
        const __m128 uu = _mm_add_ps(_mm_add_ps(_mm_mul_ps(u0, u0), _mm_mul_ps(u1, u1)), _mm_mul_ps(u2, u2));
        _mm_store_ps(zz + i, uu);
        _mm_store_ps(izz + i, _mm_div_ps(one, uu));
        _mm_store_ps(c + i, _mm_and_ps(keep, ci));
        _mm_store_ps(tol + i, _mm_or_ps(_mm_and_ps(keep, _mm_mul_ps(feas, abs4(ci))), _mm_andnot_ps(keep, inf)));
    }
    return _mm_movemask_ps(bad) != 0;
}

/// The bound slots of a box solve (diagonal_qp3_work.hpp, Work::set_bounds: the same values)
/// at the 8 floats from each pointer: lo then hi, c = lo sqrt(h) and -(hi sqrt(h)), the
/// fourth lanes never violated. Returns true when a bound is NaN, +inf below or -inf above, or
/// a finite one overflows in v.
inline bool set_bounds4(const float* lo, const float* hi, const float* sqrt_h, float* n0, float* n1, float* n2,
                        float* c, float* tol, float* il, float* zz, float* izz) {
    const float inf = detail::kInf;
    const __m128 sh = _mm_setr_ps(sqrt_h[0], sqrt_h[1], sqrt_h[2], 1.0f);
    const __m128 lo4 = _mm_setr_ps(lo[0], lo[1], lo[2], -inf), hi4 = _mm_setr_ps(hi[0], hi[1], hi[2], inf);
    const __m128 sign = _mm_set1_ps(-0.0f), vinf = _mm_set1_ps(inf),
                 vmax = _mm_set1_ps(std::numeric_limits<float>::max());
    const __m128 c_lo = _mm_mul_ps(lo4, sh), c_hi = _mm_xor_ps(_mm_mul_ps(hi4, sh), sign);
    // !(c < inf): +inf or NaN; |x| <= max && !(|c| <= max): a finite bound overflowed
    const __m128 bad = _mm_or_ps(
        _mm_or_ps(_mm_cmpnlt_ps(c_lo, vinf), _mm_cmpnlt_ps(c_hi, vinf)),
        _mm_or_ps(_mm_and_ps(_mm_cmple_ps(abs4(lo4), vmax), _mm_cmpnle_ps(abs4(c_lo), vmax)),
                  _mm_and_ps(_mm_cmple_ps(abs4(hi4), vmax), _mm_cmpnle_ps(abs4(c_hi), vmax))));
    const __m128 feas = _mm_set1_ps(detail::kFeasTol), one = _mm_set1_ps(1.0f);
    _mm_store_ps(c, c_lo);
    _mm_store_ps(c + 4, c_hi);
    _mm_store_ps(tol, _mm_mul_ps(feas, abs4(c_lo)));
    _mm_store_ps(tol + 4, _mm_mul_ps(feas, abs4(c_hi)));
    const __m128 il4 = _mm_setr_ps(sqrt_h[0], sqrt_h[1], sqrt_h[2], 0.0f);
    _mm_store_ps(il, il4);
    _mm_store_ps(il + 4, il4);
    // +-e_k with +0 elsewhere (as the scalar slots: a -0 would show in v's zeros)
    _mm_store_ps(n0, _mm_setr_ps(1.0f, 0.0f, 0.0f, 0.0f));
    _mm_store_ps(n0 + 4, _mm_setr_ps(-1.0f, 0.0f, 0.0f, 0.0f));
    _mm_store_ps(n1, _mm_setr_ps(0.0f, 1.0f, 0.0f, 0.0f));
    _mm_store_ps(n1 + 4, _mm_setr_ps(0.0f, -1.0f, 0.0f, 0.0f));
    _mm_store_ps(n2, _mm_setr_ps(0.0f, 0.0f, 1.0f, 0.0f));
    _mm_store_ps(n2 + 4, _mm_setr_ps(0.0f, 0.0f, -1.0f, 0.0f));
    _mm_store_ps(zz, one);
    _mm_store_ps(zz + 4, one);
    _mm_store_ps(izz, one);
    _mm_store_ps(izz + 4, one);
    return _mm_movemask_ps(bad) != 0;
}

/// s = N v - c for all M rows (and the bound slots M .. M + 7 when `boxed`: s = v_k - c, then
/// -v_k - c); returns the most violated slot beyond its tolerance (viol = s + tol_v + tol < 0;
/// the first of equals), -1 when none is: the scalar scan's pick. The sign bits decide the
/// common cases without a scan: none violated, or exactly one.
template <int M>
inline int slacks_pick4(const float* n0, const float* n1, const float* n2, const float* c, const float* tol,
                        const float* v, float tol_v, float* s, bool boxed) {
    constexpr int kRowVectors = M / 4;
    const __m128 x0 = _mm_set1_ps(v[0]), x1 = _mm_set1_ps(v[1]), x2 = _mm_set1_ps(v[2]), tv = _mm_set1_ps(tol_v);
    const __m128 zero = _mm_setzero_ps();
    __m128 viol[static_cast<std::size_t>(kRowVectors + 2)];
    std::uint64_t neg = 0;
    FLEET_DIAG_QP_SSE_UNROLL for (int b = 0; b < kRowVectors; ++b) {
        const __m128 sb = _mm_sub_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_load_ps(n0 + 4 * b), x0),
                                                           _mm_mul_ps(_mm_load_ps(n1 + 4 * b), x1)),
                                                _mm_mul_ps(_mm_load_ps(n2 + 4 * b), x2)),
                                     _mm_load_ps(c + 4 * b));
        _mm_store_ps(s + 4 * b, sb);
        viol[b] = _mm_add_ps(_mm_add_ps(sb, tv), _mm_load_ps(tol + 4 * b));
        neg |= static_cast<std::uint64_t>(_mm_movemask_ps(_mm_cmplt_ps(viol[b], zero))) << (4 * b);
    }
    int vectors = kRowVectors;
    if (boxed) {
        const __m128 vv = _mm_setr_ps(v[0], v[1], v[2], 0.0f);
        const __m128 neg_vv = _mm_xor_ps(vv, _mm_set1_ps(-0.0f));  // -v exactly, as the scalar -v_k
        const __m128 s_lo = _mm_sub_ps(vv, _mm_load_ps(c + M));
        const __m128 s_hi = _mm_sub_ps(neg_vv, _mm_load_ps(c + M + 4));
        _mm_store_ps(s + M, s_lo);
        _mm_store_ps(s + M + 4, s_hi);
        viol[kRowVectors] = _mm_add_ps(_mm_add_ps(s_lo, tv), _mm_load_ps(tol + M));
        viol[kRowVectors + 1] = _mm_add_ps(_mm_add_ps(s_hi, tv), _mm_load_ps(tol + M + 4));
        neg |= static_cast<std::uint64_t>(_mm_movemask_ps(_mm_cmplt_ps(viol[kRowVectors], zero))) << M;
        neg |= static_cast<std::uint64_t>(_mm_movemask_ps(_mm_cmplt_ps(viol[kRowVectors + 1], zero))) << (M + 4);
        vectors += 2;
    }
    if (neg == 0) return -1;
    if ((neg & (neg - 1)) == 0) return __builtin_ctzll(neg);
    // Two or more violated: a min reduction, then the first slot equal to it.
    __m128 best = zero;  // min(x, best) keeps best where x is NaN (never violated)
    for (int b = 0; b < vectors; ++b) best = _mm_min_ps(viol[b], best);
    best = _mm_min_ps(best, _mm_shuffle_ps(best, best, _MM_SHUFFLE(2, 3, 0, 1)));
    best = _mm_min_ps(best, _mm_shuffle_ps(best, best, _MM_SHUFFLE(1, 0, 3, 2)));
    std::uint64_t eq = 0;
    for (int b = 0; b < vectors; ++b)
        eq |= static_cast<std::uint64_t>(_mm_movemask_ps(_mm_cmpeq_ps(viol[b], best))) << (4 * b);
    return __builtin_ctzll(eq & neg);
}
#undef FLEET_DIAG_QP_SSE_UNROLL
#else
template <int M>
constexpr bool kSseRows = false;
#endif

}  // namespace fleet::planner::qp::diagonal_detail
