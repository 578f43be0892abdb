#pragma once
// DiagonalQp3<M>::Work: one solve's scaled rows and active set, and every step of
// Goldfarb-Idnani in v = H^{1/2} u with unit-normal rows, where every quantity of an active set
// of q <= 3 rows has a closed form (the straight-line course included). Included by
// diagonal_qp3_impl.hpp only; README.md in this folder has the method and tolerances.
//
// Rows: m_i = a_i / sqrt(h) (per component), n_i = m_i / |m_i|, c_i = b_i / |m_i|, slack
// s_i = n_i.v - c_i (a distance). For the active normals n_j the dual vectors p_j (in their
// span, n_i.p_j = delta_ij) are
//     q = 1:  p_1 = n_1 / |n_1|^2
//     q = 2:  d = n_1 x n_2,  p_1 = (n_2 x d) / |d|^2,  p_2 = (d x n_1) / |d|^2
//     q = 3:  p_1 = (n_2 x n_3) / det,  p_2 = (n_3 x n_1) / det,  p_3 = (n_1 x n_2) / det.
// A new row n moves the active multipliers by r_j = p_j.n per unit step, and v along its part
// outside the active span: z = n (q = 0), (n_1 x n) x n_1 / |n_1|^2 (q = 1),
// d (d.n) / |d|^2 (q = 2), 0 (q = 3). |z|^2 comes from the cross products, not from
// 1 - cos^2, so it keeps its relative accuracy on the nearly parallel rows a large slack
// weight makes.
//
// Speed: the row loops are SSE2 four rows a vector where the host has it and M is a multiple of
// 4 (diagonal_qp3_simd.hpp, the same operations); elsewhere branch-free and free of float
// reductions (kRowLoop). The rest is a few dozen scalar operations per active-set change.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include "diagonal_qp3.hpp"
#include "diagonal_qp3_simd.hpp"

// Loops over the 3 components and the pick loop are unrolled for speed (GCC does not at -O2),
// and the report is inlined into its three callers (28 fewer of the 630 instructions of a cold
// M = 8 solve at -O2); neither when optimising for size (-Os). (Inlining the active-set steps
// measured slower: more code for the same work.)
#if defined(__OPTIMIZE_SIZE__)
#define FLEET_DIAG_QP_UNROLL
#define FLEET_DIAG_QP_INLINE
#else
#define FLEET_DIAG_QP_UNROLL _Pragma("GCC unroll 8")
#define FLEET_DIAG_QP_INLINE __attribute__((always_inline)) inline
#endif

namespace fleet::planner::qp {

namespace diagonal_detail {
// Tolerances are the general solver's (detail::kFeasTol, kDepTol, kDepTol2 of
// dense_qp_impl.hpp): violation below -kFeasTol (|v|_max + |c_i|) in distances, dependence
// below kDepTol of a row's (unit) length.

/// Row loops run over all M rows where the target has vector instructions (a fixed trip
/// count the compiler vectorises; the masks keep rows past p.rows out), over the p.rows rows
/// in use on a scalar core, where a loop's cost is its trip count.
#if defined(__SSE2__) || defined(__ARM_NEON) || defined(__AVX__)
constexpr bool kRowLoop = true;
#else
constexpr bool kRowLoop = false;
#endif

/// x where mask is all ones, +0 where it is 0, on the bits: a select the compiler vectorises
/// (a float ?: in a loop it keeps as a branch).
inline float masked(float x, std::int32_t mask) {
    std::int32_t b;
    std::memcpy(&b, &x, sizeof b);
    b &= mask;
    std::memcpy(&x, &b, sizeof x);
    return x;
}

inline float dot3(const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline void cross3(const float* a, const float* b, float* c) {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}
}  // namespace diagonal_detail

template <int M>
struct DiagonalQp3<M>::Work {
    /// Slots: the rows 0 .. M-1, then the bounds (a box solve only): kLo + k is v_k >= c, kHi + k
    /// is -v_k >= c (normals +-e_k), kLo + 3 and kHi + 3 never violated (a vector's fourth lane).
    static constexpr int kLo = static_cast<int>(kMs);
    static constexpr int kHi = kLo + 4;
    static constexpr std::size_t kSlots = kMs + 8;
    alignas(16) float n0[kSlots], n1[kSlots], n2[kSlots];  ///< unit normals n_i by component (0: zero or unused row)
    alignas(16) float c[kSlots];    ///< c_i (0 for an unused row, -inf for an absent bound)
    alignas(16) float il[kSlots];   ///< 1 / |m_i|: lambda_i = lam_i il_i (sqrt(h_k) for a bound)
    alignas(16) float tol[kSlots];  ///< kFeasTol |c_i|; +inf while row i is active and for an unused row
    alignas(16) float s[kSlots];    ///< slacks at v
    alignas(16) float nsq[kSlots];   ///< |n_i|^2 and its inverse, for the step from no active row
    alignas(16) float inv_nsq[kSlots];  ///< (SSE: in the scaling, off the critical path)
    bool boxed = false;  ///< the bound slots are in use
    float v0[3];
    float v[3];
    float vmax = 0.0f;  ///< largest |v_k| so far (rounding of v is a few ulps of it)
    // Active set, in order: normals, multipliers, rows, dual vectors.
    float an[3][3];
    float ac[3];
    float lam[3] = {0.0f, 0.0f, 0.0f};
    int act[3] = {0, 0, 0};
    int q = 0;
    int loop = 0;  ///< trip count of the row loops (kRowLoop)
    int refines = 0;  ///< refinement rounds done (a straight line hands over after its first)
    int drops = 0;    ///< rows dropped so far (each a partial step whose rounding stays in v)
    float pd[3][3];
    float d[3];           ///< q = 2: n_1 x n_2
    float inv_dd = 0.0f;  ///< q = 2: 1 / |d|^2
    float inv_nn = 1.0f;  ///< q = 1: 1 / |n_1|^2

    /// |n_i|^2 as dot3(n_i, n_i) computes it, and 1 / |n_i|^2: the step from v with no active
    /// row is -s_i / |n_i|^2, taken as -s_i (1 / |n_i|^2) so that the divide can be done ahead
    /// for all rows at once (the same bits either way).
    float zz0(int i) const {
        if constexpr (diagonal_detail::kSseRows<M>) return nsq[i];
        float m[3];
        row(i, m);
        return diagonal_detail::dot3(m, m);
    }
    float inv_zz0(int i, float zz_i) const {
        if constexpr (diagonal_detail::kSseRows<M>) return inv_nsq[i];
        return 1.0f / zz_i;
    }

    void row(int i, float* m) const {
        m[0] = n0[i];
        m[1] = n1[i];
        m[2] = n2[i];
    }

    /// s = N v - c for the rows (vmax follows v); returns the most violated row beyond its
    /// tolerance (the first of equals), -1 when none is. In SSE2 the sign bits of the
    /// violations decide the common cases; the scalar scan's compares are well predicted.
    int slacks_and_pick() {
        using namespace diagonal_detail;
        FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) vmax = detail::max_f(vmax, std::fabs(v[k]));
        const float v_0 = v[0], v_1 = v[1], v_2 = v[2], tol_v = detail::kFeasTol * vmax;
#if defined(__SSE2__)
        if constexpr (kSseRows<M>) return slacks_pick4<M>(n0, n1, n2, c, tol, v, tol_v, s, boxed);
#endif
        const int n = diagonal_detail::kRowLoop ? M : loop;  // a constant trip count vectorises whole
        float viol[kSlots];
        for (int i = 0; i < n; ++i) {
            s[i] = n0[i] * v_0 + n1[i] * v_1 + n2[i] * v_2 - c[i];
            viol[i] = s[i] + tol_v + tol[i];  // < 0: violated (never for NaN)
        }
        int pick = -1;
        float best = 0.0f;
        FLEET_DIAG_QP_UNROLL for (int i = 0; i < n; ++i) {
            if (viol[i] < best) best = viol[i], pick = i;
        }
        if (boxed) {
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) {
                s[kLo + k] = v[k] - c[kLo + k];
                s[kHi + k] = -v[k] - c[kHi + k];
            }
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) {
                const float lo = s[kLo + k] + tol_v + tol[kLo + k];
                if (lo < best) best = lo, pick = kLo + k;
            }
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) {
                const float hi = s[kHi + k] + tol_v + tol[kHi + k];
                if (hi < best) best = hi, pick = kHi + k;
            }
        }
        return pick;
    }

    /// The bound slots of a box solve from lo, hi (u) and sqrt(h); true when a bound is NaN, is
    /// +inf below or -inf above (nothing satisfies it), or a finite one overflows in v.
    bool set_bounds(const float* lo, const float* hi, const float* sqrt_h) {
        boxed = true;
#if defined(__SSE2__)
        if constexpr (diagonal_detail::kSseRows<M>)
            return diagonal_detail::set_bounds4(lo, hi, sqrt_h, n0 + kLo, n1 + kLo, n2 + kLo, c + kLo, tol + kLo,
                                                il + kLo, nsq + kLo, inv_nsq + kLo);
#endif
        constexpr float kMax = std::numeric_limits<float>::max();
        bool bad = false;
        for (int i = kLo; i < kHi + 4; ++i) n0[i] = n1[i] = n2[i] = il[i] = 0.0f;
        c[kLo + 3] = c[kHi + 3] = -detail::kInf;
        tol[kLo + 3] = tol[kHi + 3] = detail::kInf;
        for (int k = 0; k < 3; ++k) {
            const float c_lo = lo[k] * sqrt_h[k], c_hi = -(hi[k] * sqrt_h[k]);
            // -inf is an absent bound; +inf, NaN or a finite bound's overflow go to the general solver
            bad = bad || !(c_lo < detail::kInf) || !(c_hi < detail::kInf) ||
                  (std::fabs(lo[k]) <= kMax && !(std::fabs(c_lo) <= kMax)) ||
                  (std::fabs(hi[k]) <= kMax && !(std::fabs(c_hi) <= kMax));
            float* n[3] = {n0, n1, n2};
            n[k][kLo + k] = 1.0f;
            n[k][kHi + k] = -1.0f;
            c[kLo + k] = c_lo;
            c[kHi + k] = c_hi;
            tol[kLo + k] = detail::kFeasTol * std::fabs(c_lo);  // +inf for an absent bound
            tol[kHi + k] = detail::kFeasTol * std::fabs(c_hi);
            il[kLo + k] = il[kHi + k] = sqrt_h[k];
            nsq[kLo + k] = nsq[kHi + k] = inv_nsq[kLo + k] = inv_nsq[kHi + k] = 1.0f;
        }
        return bad;
    }

    /// Dual vectors of the active normals (and d, inv_dd when q = 2).
    void rebuild() {
        using namespace diagonal_detail;
        float t[3];
        if (q == 1) {
            inv_nn = 1.0f / dot3(an[0], an[0]);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) pd[0][k] = an[0][k] * inv_nn;
        } else if (q == 2) {
            cross3(an[0], an[1], d);
            inv_dd = 1.0f / dot3(d, d);
            cross3(an[1], d, t);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) pd[0][k] = t[k] * inv_dd;
            cross3(d, an[0], t);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) pd[1][k] = t[k] * inv_dd;
        } else if (q == 3) {
            float t1[3], t2[3];
            cross3(an[1], an[2], t);
            cross3(an[2], an[0], t1);
            cross3(an[0], an[1], t2);
            const float inv_det = 1.0f / dot3(an[0], t);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) {
                pd[0][k] = t[k] * inv_det;
                pd[1][k] = t1[k] * inv_det;
                pd[2][k] = t2[k] * inv_det;
            }
        }
    }

    /// For a new unit row m: the primal direction z, its |z|^2 (= z.m) and the change r of the
    /// active multipliers (r_j = 0 for j >= q).
    void direction(const float* m, float* z, float& zz, float* r) const {
        using namespace diagonal_detail;
        r[0] = r[1] = r[2] = 0.0f;
        for (int j = 0; j < q; ++j) r[j] = dot3(pd[j], m);
        if (q == 0) {
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) z[k] = m[k];
            zz = dot3(m, m);
        } else if (q == 1) {
            float w[3];
            cross3(an[0], m, w);
            cross3(w, an[0], z);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) z[k] *= inv_nn;  // |n_1| is 1 up to rounding (or FLT_MIN)
            zz = dot3(w, w) * inv_nn;
        } else if (q == 2) {
            const float dm = dot3(d, m);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) z[k] = d[k] * (dm * inv_dd);
            zz = dm * dm * inv_dd;
        } else {
            z[0] = z[1] = z[2] = 0.0f;
            zz = 0.0f;
        }
    }

    void add(int i, float lam_i) {
        row(i, an[q]);
        ac[q] = c[i];
        lam[q] = lam_i;
        act[q] = i;
        tol[i] = detail::kInf;
        ++q;
        rebuild();
    }

    void drop(int j) {
        ++drops;
        tol[act[j]] = detail::kFeasTol * std::fabs(c[act[j]]);
        for (int k = j; k + 1 < q; ++k) {
            for (int e = 0; e < 3; ++e) an[k][e] = an[k + 1][e];
            ac[k] = ac[k + 1];
            lam[k] = lam[k + 1];
            act[k] = act[k + 1];
        }
        --q;
        lam[q] = 0.0f;
        rebuild();
    }

    /// The cold solve's common course in straight-line code: from v0, add the most violated row
    /// up to three times, each a full step (no multiplier reaching zero on the way, no
    /// dependent row), then finish(): at most one refinement. The arithmetic is the
    /// general loop's, operation for operation, without its active-set bookkeeping. Returns
    /// true when the solve is done (v, q, act, lam set); false when it needs the general loop,
    /// with the work in the loop's state after the `it` steps taken (the loop goes on from
    /// there).
    bool straight_line(int& it) {
        using namespace diagonal_detail;
        float m1[3], m2[3], m3[3], z[3];
        it = 0;
        const int i = slacks_and_pick();
        if (i < 0) return true;
        // q = 0 -> 1: z = n_i, |z|^2 = |n_i|^2.
        row(i, m1);
        const float zz1 = zz0(i);
        if (!(zz1 > detail::kDepTol2)) return false;
        const float inv_nn1 = inv_zz0(i, zz1);  // 1 / |n_1|^2, also for the next add
        const float t1 = -s[i] * inv_nn1;
        FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) v[k] += t1 * m1[k];
        float lam1 = t1;
        tol[i] = detail::kInf;
        it = 1;
        const int j = slacks_and_pick();
        if (j < 0) return finish(1, i, -1, -1, lam1, 0.0f, 0.0f);
        // q = 1 -> 2: p_1 = n_1 / |n_1|^2, z = (n_1 x m) x n_1 / |n_1|^2.
        row(j, m2);
        float lam2;
        {
            float p1[3], w[3];
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) p1[k] = m1[k] * inv_nn1;
            const float r1 = dot3(p1, m2);
            cross3(m1, m2, w);
            cross3(w, m1, z);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) z[k] *= inv_nn1;
            const float zz = dot3(w, w) * inv_nn1;
            const float s_pick = s[j];
            // dependent, or a partial step (a drop): the general loop
            if (!(zz > detail::kDepTol2) || (r1 > 0.0f && lam1 * zz < -s_pick * r1))
                return hand_over(1, i, -1, -1, lam1, 0.0f, 0.0f);
            const float t = -s_pick / zz;
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) v[k] += t * z[k];
            lam1 = detail::pos_part(lam1 - t * r1);
            lam2 = t;
        }
        tol[j] = detail::kInf;
        it = 2;
        const int l = slacks_and_pick();
        if (l < 0) return finish(2, i, j, -1, lam1, lam2, 0.0f);
        // q = 2 -> 3: d = n_1 x n_2, p_1 = (n_2 x d) / |d|^2, p_2 = (d x n_1) / |d|^2,
        // z = d (d.m) / |d|^2.
        row(l, m3);
        float lam3;
        {
            float dd[3], t3[3], p1[3], p2[3];
            cross3(m1, m2, dd);
            const float inv_dd2 = 1.0f / dot3(dd, dd);
            cross3(m2, dd, t3);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) p1[k] = t3[k] * inv_dd2;
            cross3(dd, m1, t3);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) p2[k] = t3[k] * inv_dd2;
            const float r1 = dot3(p1, m3), r2 = dot3(p2, m3);
            const float dm = dot3(dd, m3);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) z[k] = dd[k] * (dm * inv_dd2);
            const float zz = dm * dm * inv_dd2;
            const float s_pick = s[l];
            // the general loop's partial-step choice: the smallest lam_j / r_j over r_j > 0
            int lim = -1;
            float lam_l = 0.0f, r_l = 1.0f;
            if (r1 > 0.0f) lim = 0, lam_l = lam1, r_l = r1;
            if (r2 > 0.0f && (lim < 0 || lam2 * r_l < lam_l * r2)) lim = 1, lam_l = lam2, r_l = r2;
            if (!(zz > detail::kDepTol2) || (lim >= 0 && lam_l * zz < -s_pick * r_l))
                return hand_over(2, i, j, -1, lam1, lam2, 0.0f);
            const float t = -s_pick / zz;
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) v[k] += t * z[k];
            lam1 = detail::pos_part(lam1 - t * r1);
            lam2 = detail::pos_part(lam2 - t * r2);
            lam3 = t;
        }
        tol[l] = detail::kInf;
        it = 3;
        if (slacks_and_pick() >= 0) return hand_over(3, i, j, l, lam1, lam2, lam3);
        return finish(3, i, j, l, lam1, lam2, lam3);
    }

    /// A warm start from one row in straight-line code (the loop's arithmetic): the row as an
    /// equality, done when its multiplier is >= 0 and no row is violated. Otherwise the work
    /// is in the loop's state after the warm start, `it` the drops taken.
    bool warm_line(int i, int& it) {
        using namespace diagonal_detail;
        float m1[3], p1[3], dw[3];
        row(i, m1);
        it = 0;
        const float nn1 = zz0(i);
        if (!(nn1 > detail::kDepTol2) || !(c[i] > -detail::kInf)) return false;  // dependent (a zero row) or a bound now absent: left out
        const float inv_nn1 = inv_zz0(i, nn1);  // the scaling's, where it has one: no divide here
        FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) p1[k] = m1[k] * inv_nn1;
        const float res = c[i] - dot3(m1, v0);
        FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) dw[k] = 0.0f + res * p1[k];
        const float lam1 = dot3(p1, dw);
        if (lam1 < 0.0f) {  // dropped: the loop starts from v0
            it = 1;
            return false;
        }
        FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) v[k] = v0[k] + dw[k];
        tol[i] = detail::kInf;
        if (slacks_and_pick() >= 0) return hand_over(1, i, -1, -1, lam1, 0.0f, 0.0f);
        return finish(1, i, -1, -1, lam1, 0.0f, 0.0f);
    }

    /// The straight lines' end, as the general loop ends: a drifted result (the rows undid most
    /// of v0: a nominal velocity far beyond the box) is refined once and the rows checked
    /// again; one violated then goes to the loop (its second round).
    bool finish(int q_end, int i, int j, int l, float lam1, float lam2, float lam3) {
        if (drifted()) {
            hand_over(q_end, i, j, l, lam1, lam2, lam3);
            refine();
            refines = 1;
            return slacks_and_pick() < 0;
        }
        set_active(q_end, i, j, l, lam1, lam2, lam3);  // what report() reads
        return true;
    }

    /// Writes straight_line's active set as the general loop keeps it (the dual vectors too).
    bool hand_over(int q_now, int i, int j, int l, float lam1, float lam2, float lam3) {
        set_active(q_now, i, j, l, lam1, lam2, lam3);
        for (int e = 0; e < q_now; ++e) {
            row(act[e], an[e]);
            ac[e] = c[act[e]];
        }
        rebuild();
        return false;
    }

    void set_active(int q_now, int i, int j, int l, float lam1, float lam2, float lam3) {
        q = q_now;
        act[0] = i, act[1] = j, act[2] = l;
        lam[0] = lam1, lam[1] = lam2, lam[2] = lam3;
    }

    /// The general solver's refinement test: the iterates were much larger than the result (the
    /// rows undid most of v0), so its rounding may show in a small v.
    bool drifted() const {
        float v_abs = 0.0f;
        FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) v_abs = detail::max_f(v_abs, std::fabs(v[k]));
        return vmax > detail::kRefineRatio * v_abs;
    }

    /// v = the optimum with the active rows as equalities; lam its multipliers (unclamped).
    /// Returns the entry with the most negative multiplier, -1 when none is negative.
    int equality_optimum() {
        using namespace diagonal_detail;
        float w[3] = {0.0f, 0.0f, 0.0f};
        for (int j = 0; j < q; ++j) {
            const float res = ac[j] - dot3(an[j], v0);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) w[k] += res * pd[j][k];
        }
        FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) v[k] = v0[k] + w[k];
        int worst = -1;
        float lam_min = 0.0f;
        for (int j = 0; j < q; ++j) {
            lam[j] = dot3(pd[j], w);
            if (lam[j] < lam_min) lam_min = lam[j], worst = j;
        }
        return worst;
    }

    /// One refinement on the active set from the current v: v - v0 loses its part outside the
    /// active span (stationarity), then v moves onto the active rows along the dual vectors,
    /// and the multipliers are those of the refined v - v0. Rounding of the steps (a few ulps
    /// of |v|_max) then no longer shows in a small v.
    void refine() {
        using namespace diagonal_detail;
        float dv[3], e[3];
        FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) e[k] = dv[k] = v[k] - v0[k];
        for (int j = 0; j < q; ++j) {
            const float l = dot3(pd[j], dv);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) e[k] -= l * an[j][k];
        }
        FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) v[k] -= e[k];
        float dp[3] = {0.0f, 0.0f, 0.0f};
        for (int j = 0; j < q; ++j) {
            const float res = ac[j] - dot3(an[j], v);
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) dp[k] += res * pd[j][k];
        }
        FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) {
            v[k] += dp[k];
            dv[k] = v[k] - v0[k];
        }
        for (int j = 0; j < q; ++j) lam[j] = detail::pos_part(dot3(pd[j], dv));
        vmax = 0.0f;  // slacks_and_pick takes it from the refined v
    }
};

}  // namespace fleet::planner::qp

