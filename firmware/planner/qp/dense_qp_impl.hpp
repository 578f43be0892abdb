#pragma once
// DenseQp<N, M>::solve: Goldfarb-Idnani dual active set in float with plain arrays.
// Included by dense_qp.hpp only; README.md in this folder has the method, bounds and
// tolerances.
//
// Notation: H = L L^T, rows used scaled, ah_i = a_i s_i, bh_i = b_i s_i with s_i = 1 / |a_i|_1
// (slacks, multipliers and tolerances then do not depend on how a row is scaled, and sums of
// squares cannot overflow; lambda_i = lam_i s_i). J = L^{-T} Q with Q orthogonal; for the
// active normals N_A, L^{-1} N_A = Q1 R with R upper triangular (q x q). The first q columns
// of J span H^{-1} N_A, the others (J2) its H-orthogonal complement: for a row a with
// d = J^T a, z = J2 d2 is the primal step that moves a.u and keeps the active rows, and
// r = R^{-1} d1 the matching change of the active multipliers.
//
// Speed: every small loop runs over all N slots (unrolled), with R's unused columns, rinv and
// lam kept at zero past q so the extra slots contribute exact zeros; row loops run over the
// p.rows rows in use straight from A's column-major storage (rows past p.rows are never read:
// a problem sized for peer rows it does not have pays nothing for them, which matters on a
// core without SIMD, where a loop's cost is its trip count).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "dense_qp.hpp"

// The small loops over N are unrolled for speed; not when optimising for size (-Os, the
// MinSizeRel firmware build), where unrolling every instantiation would cost flash.
#if defined(__OPTIMIZE_SIZE__)
#define FLEET_QP_UNROLL
#define FLEET_QP_INLINE
#else
#define FLEET_QP_UNROLL _Pragma("GCC unroll 8")
#define FLEET_QP_INLINE [[gnu::always_inline]]
#endif

namespace fleet::planner::qp {

namespace detail {
constexpr float kInf = std::numeric_limits<float>::infinity();
/// Row i counts as violated when its scaled slack is below -kFeasTol (|u|_max + |bh_i|), |u|_max
/// the largest iterate so far: a few ulps of what the slack is built from (u is reached as
/// u0 + steps), so rounding never re-adds a satisfied row.
constexpr float kFeasTol = 1.0e-6f;
/// A row is linearly dependent on the active set when its part outside their span is below
/// kDepTol of its length, in the H^{-1} metric: |J2^T a| <= kDepTol |J^T a|.
constexpr float kDepTol = 1.0e-5f;
constexpr float kDepTol2 = kDepTol * kDepTol;
/// Refine the result when the largest iterate exceeded |u| by this factor (rounding of u is
/// then above ~1e-6 of |u|).
constexpr float kRefineRatio = 4.0f;
/// Refinement rounds at most (each followed by a check of all rows at the refined point).
constexpr int kMaxRefines = 3;
/// A pivot below this fraction of H_jj marks H ill-conditioned by correlation (stationarity
/// then gets refined; 1 always refines, 0 never).
constexpr float kIllPivot = 0.5f;
/// Cholesky pivot j must keep this fraction of H_jj: H singular in float is rejected.
constexpr float kPivotTol = 1.0e-6f;

inline float abs_f(float v) { return std::fabs(v); }
inline float max_f(float a, float b) { return a > b ? a : b; }
/// max(v, 0) on the bits (sign bit set: 0): a float select against a constant tends to
/// compile to a branch, which mispredicts on random data.
inline float pos_part(float v) {
    std::int32_t b;
    std::memcpy(&b, &v, sizeof b);
    b &= ~(b >> 31);
    std::memcpy(&v, &b, sizeof v);
    return v;
}
}  // namespace detail

template <int N, int M>
struct DenseQp<N, M>::Work {
    float J[kN][kN];       ///< J[c][i] = J(i, c)
    float R[kN][kN] = {};  ///< R[c][r] = R(r, c); columns >= q zero
    float rinv[kN] = {};   ///< 1 / R(j, j); 0 for j >= q
    float free[kN];        ///< 1 for slots >= q (columns of J2), else 0
    float lam[kN] = {};    ///< multipliers of the active scaled rows (order of act); 0 for j >= q
    float x[kN];           ///< iterate u
    int act[kN] = {};      ///< active rows, in the order of R's columns
    int q = 0;
    std::uint32_t mask = 0;
    float sc[kMs];         ///< 1 / |a_i|_1; 0 for a zero row (rows 0 .. p.rows-1 only)
    float tb[kMs];         ///< kFeasTol |bh_i|
    float tg[kMs];         ///< tb, or +inf for an active row (may not be added again); rows past p.rows unused

    /// d = J^T ah_row.
    FLEET_QP_INLINE void project(const QpProblem<N, M>& p, int row, float* d) const {
        float a[kN];
        FLEET_QP_UNROLL for (int k = 0; k < N; ++k) a[k] = p.A(row, k) * sc[row];
        FLEET_QP_UNROLL for (int c = 0; c < N; ++c) {
            float s = 0.0f;
            FLEET_QP_UNROLL for (int k = 0; k < N; ++k) s += J[c][k] * a[k];
            d[c] = s;
        }
    }

    /// r = R^{-1} d (r_j = 0 for j >= q).
    FLEET_QP_INLINE void back_solve(const float* d, float* r) const {
        FLEET_QP_UNROLL for (int j = N - 1; j >= 0; --j) {
            float s = d[j];
            FLEET_QP_UNROLL for (int k = j + 1; k < N; ++k) s -= R[k][j] * r[k];
            r[j] = s * rinv[j];
        }
    }

    /// w = R^{-T} c (w_j = 0 for j >= q).
    FLEET_QP_INLINE void forward_solve(const float* c, float* w) const {
        FLEET_QP_UNROLL for (int j = 0; j < N; ++j) {
            float s = c[j];
            FLEET_QP_UNROLL for (int k = 0; k < j; ++k) s -= R[j][k] * w[k];
            w[j] = s * rinv[j];
        }
    }

    /// x += J w.
    FLEET_QP_INLINE void step(const float* w) {
        FLEET_QP_UNROLL for (int c = 0; c < N; ++c)
            FLEET_QP_UNROLL for (int i = 0; i < N; ++i) x[i] += w[c] * J[c][i];
    }

    /// Scaled residuals bh - ah.v of the active rows (0 for j >= q).
    FLEET_QP_INLINE void active_residual(const QpProblem<N, M>& p, const float* v, float* res) const {
        FLEET_QP_UNROLL for (int j = 0; j < N; ++j) {
            res[j] = 0.0f;
            if (j >= q) continue;
            const int i = act[j];
            float s = p.b(i);
            FLEET_QP_UNROLL for (int k = 0; k < N; ++k) s -= p.A(i, k) * v[k];
            res[j] = s * sc[i];
        }
    }

    /// Scaled slacks of the p.rows rows at x.
    FLEET_QP_INLINE void slacks(const QpProblem<N, M>& p, float* s) const {
        float xk[kN];
        FLEET_QP_UNROLL for (int k = 0; k < N; ++k) xk[k] = x[k];
        for (int i = 0; i < p.rows; ++i) s[i] = -p.b(i);
        FLEET_QP_UNROLL for (int k = 0; k < N; ++k)
            for (int i = 0; i < p.rows; ++i) s[i] += p.A(i, k) * xk[k];
        for (int i = 0; i < p.rows; ++i) s[i] *= sc[i];
    }

    /// One step of iterative refinement of the KKT system of the active set, residuals from
    /// the original data: slack residual r of the active rows and, with `stationarity`,
    /// g = Hu + f - A^T lambda; then du = J1 R^{-T} r - J2 J2^T g, dlam = R^{-1} (R^{-T} r + J1^T g).
    void refine(const QpProblem<N, M>& p, bool stationarity) {
        float res[kN], v[kN], dl[kN], e[kN] = {};
        active_residual(p, x, res);
        forward_solve(res, v);
        if (stationarity) {
            float g[kN];
            FLEET_QP_UNROLL for (int r = 0; r < N; ++r) {
                float acc = p.f(r);
                FLEET_QP_UNROLL for (int c = 0; c < N; ++c) acc += 0.5f * (p.H(r, c) + p.H(c, r)) * x[c];
                g[r] = acc;
            }
            for (int j = 0; j < q; ++j) {
                const float lj = lam[j] * sc[act[j]];
                FLEET_QP_UNROLL for (int r = 0; r < N; ++r) g[r] -= p.A(act[j], r) * lj;
            }
            FLEET_QP_UNROLL for (int c = 0; c < N; ++c) {
                float acc = 0.0f;
                FLEET_QP_UNROLL for (int i = 0; i < N; ++i) acc += J[c][i] * g[i];
                e[c] = acc;
            }
        }
        float dx[kN], vd[kN];
        FLEET_QP_UNROLL for (int c = 0; c < N; ++c) {
            dx[c] = c < q ? v[c] : -e[c];
            vd[c] = v[c] + e[c];  // back_solve ignores slots >= q
        }
        back_solve(vd, dl);
        step(dx);
        FLEET_QP_UNROLL for (int j = 0; j < N; ++j) lam[j] = detail::pos_part(lam[j] + dl[j]);
    }

    /// Appends `row` with d = J^T ah (|d[q..N)|^2 = d2 > 0): the Householder reflection of
    /// slots q..N-1 that maps d[q..N) to (sigma, 0, ..), applied to J's columns; d[0..q) and
    /// sigma become R's column q.
    FLEET_QP_INLINE void add(const float* d, float d2, int row, float lam_row) {
        if (q < 0 || q >= N) return;  // unreachable (d2 > 0 needs q < N); keeps the bounds evident
        const float n = std::sqrt(d2);
        const float dq = d[q];
        const float sigma = dq >= 0.0f ? -n : n;  // v_q = dq - sigma without cancellation
        const float beta = 1.0f / (n * (n + detail::abs_f(dq)));  // 2 / v^T v
        float v[kN];
        FLEET_QP_UNROLL for (int k = 0; k < N; ++k) v[k] = k < q ? 0.0f : (k == q ? dq - sigma : d[k]);
        FLEET_QP_UNROLL for (int i = 0; i < N; ++i) {
            float w = 0.0f;
            FLEET_QP_UNROLL for (int k = 0; k < N; ++k) w += J[k][i] * v[k];
            w *= beta;
            FLEET_QP_UNROLL for (int k = 0; k < N; ++k) J[k][i] -= w * v[k];
        }
        FLEET_QP_UNROLL for (int i = 0; i < N; ++i) R[q][i] = i < q ? d[i] : (i == q ? sigma : 0.0f);
        rinv[q] = 1.0f / sigma;
        act[q] = row;
        lam[q] = lam_row;
        free[q] = 0.0f;
        tg[row] = detail::kInf;
        mask |= 1u << static_cast<unsigned>(row);
        ++q;
    }

    /// Removes active entry l: R loses column l (upper Hessenberg from there), Givens on
    /// rows (j, j+1) restore the triangle and the same rotations keep L^{-1} N_A = Q1 R.
    FLEET_QP_INLINE void drop(int l) {
        if (l < 0 || l >= q || q > N) return;  // unreachable; keeps the bounds evident
        tg[act[l]] = tb[act[l]];
        mask &= ~(1u << static_cast<unsigned>(act[l]));
        for (int c = l; c + 1 < q; ++c) {
            FLEET_QP_UNROLL for (int i = 0; i < N; ++i) R[c][i] = R[c + 1][i];
            act[c] = act[c + 1];
            lam[c] = lam[c + 1];
        }
        --q;
        FLEET_QP_UNROLL for (int i = 0; i < N; ++i) R[q][i] = 0.0f;
        rinv[q] = 0.0f;
        lam[q] = 0.0f;
        act[q] = 0;
        free[q] = 1.0f;
        for (int j = l; j < q; ++j) {
            const float a0 = R[j][j], a1 = R[j][j + 1];
            const float h = std::sqrt(a0 * a0 + a1 * a1);  // > 0: a1 was a diagonal entry
            const float inv = 1.0f / h;
            const float c = a0 * inv, s = a1 * inv;
            for (int k = j; k < q; ++k) {
                const float u = R[k][j], v = R[k][j + 1];
                R[k][j] = c * u + s * v;
                R[k][j + 1] = c * v - s * u;
            }
            R[j][j + 1] = 0.0f;
            rinv[j] = inv;
            FLEET_QP_UNROLL for (int i = 0; i < N; ++i) {
                const float u = J[j][i], v = J[j + 1][i];
                J[j][i] = c * u + s * v;
                J[j + 1][i] = c * v - s * u;
            }
        }
    }
};

template <int N, int M>
bool DenseQp<N, M>::factor(const Eigen::Matrix<float, N, N>& H) {
    if (h_cached_) {
        bool same = true;
        FLEET_QP_UNROLL for (int k = 0; k < N * N; ++k) same &= H.data()[k] == h_cache_[k];
        if (same) return true;
    }
    h_cached_ = false;
    bool ill = false;
    float L[kN][kN];  // L[i][j], lower triangle
    float inv[kN];    // 1 / L[j][j]
    FLEET_QP_UNROLL for (int j = 0; j < N; ++j) {
        float piv = H(j, j);
        FLEET_QP_UNROLL for (int k = 0; k < j; ++k) piv -= L[j][k] * L[j][k];
        // Fails for NaN, H_jj <= 0 and a pivot lost to cancellation (H singular in float).
        if (!(piv > detail::kPivotTol * H(j, j)) || !(piv > 0.0f)) return false;
        ill |= !(piv > detail::kIllPivot * H(j, j));
        L[j][j] = std::sqrt(piv);
        inv[j] = 1.0f / L[j][j];
        FLEET_QP_UNROLL for (int i = j + 1; i < N; ++i) {
            float s = 0.5f * (H(i, j) + H(j, i));  // u^T H u only sees the symmetric part
            FLEET_QP_UNROLL for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
            L[i][j] = s * inv[j];
        }
    }
    // J0 = L^{-T}: row c of L^{-1} by forward substitution is column c of J0.
    FLEET_QP_UNROLL for (int c = 0; c < N; ++c) {
        FLEET_QP_UNROLL for (int r = 0; r < c; ++r) {
            float s = 0.0f;
            FLEET_QP_UNROLL for (int k = r; k < c; ++k) s += L[c][k] * j0_[k][r];
            j0_[c][r] = -s * inv[c];
        }
        j0_[c][c] = inv[c];
        FLEET_QP_UNROLL for (int r = c + 1; r < N; ++r) j0_[c][r] = 0.0f;
    }
    // H^{-1} = J0 J0^T (symmetric), so that u0 = -H^{-1} f is a single product per solve.
    FLEET_QP_UNROLL for (int r = 0; r < N; ++r)
        FLEET_QP_UNROLL for (int c = 0; c < N; ++c) {
            float s = 0.0f;
            FLEET_QP_UNROLL for (int k = (r > c ? r : c); k < N; ++k) s += j0_[k][r] * j0_[k][c];
            hinv_[c][r] = s;
        }
    FLEET_QP_UNROLL for (int k = 0; k < N * N; ++k) h_cache_[k] = H.data()[k];
    h_ill_ = ill;
    h_cached_ = true;
    return true;
}

template <int N, int M>
QpStatus DenseQp<N, M>::solve(const QpProblem<N, M>& p, QpSolution<N, M>& out, bool warm_start) {
    using detail::abs_f;
    using detail::kInf;
    using detail::max_f;
    const int rows = p.rows;
    const std::uint32_t warm = (warm_start && rows == warm_rows_) ? warm_mask_ : 0u;
    warm_mask_ = 0;  // set again only by an Optimal solve
    auto invalid = [&out]() {
        out.u.setZero();
        out.lambda.setZero();
        out.active_mask = 0;
        out.active_count = 0;
        out.iterations = 0;
        out.status = QpStatus::InvalidInput;
        return out.status;
    };
    if (rows < 0 || rows > M || !factor(p.H)) return invalid();  // NaN in H fails the factor too

    Work w;
    // Row scales and tolerances; finiteness of A and b on the way (v - v is 0 for finite v,
    // NaN for NaN and inf). A zero row is satisfied (b <= 0) or contradicts itself (b > 0).
    // One pass over the rows in use, branch-free (|a_i|_1 summed in column order, k = 0..N-1).
    int bad = 0;  // bit 0: NaN or inf in a used row; bit 1: a zero row with b > 0
    for (int i = 0; i < rows; ++i) {
        float n1 = 0.0f;
        FLEET_QP_UNROLL for (int k = 0; k < N; ++k) n1 += abs_f(p.A(i, k));
        const float bi = p.b(i);
        const int zero = !(n1 >= std::numeric_limits<float>::min());
        const int non_finite = !((n1 - n1) + (bi - bi) == 0.0f);
        bad |= non_finite | ((zero & (bi > 0.0f)) << 1);
        w.sc[i] = zero ? 0.0f : 1.0f / n1;
        w.tb[i] = detail::kFeasTol * abs_f(bi) * w.sc[i];
        w.tg[i] = w.tb[i];
    }
    // Unconstrained minimum u0 = -H^{-1} f.
    float u0[kN];
    float nan_probe = 0.0f;
    FLEET_QP_UNROLL for (int r = 0; r < N; ++r) {
        float s = 0.0f;
        FLEET_QP_UNROLL for (int c = 0; c < N; ++c) s -= hinv_[c][r] * p.f(c);
        u0[r] = s;
        nan_probe += s - s;  // NaN or inf in f
    }
    if ((bad & 1) != 0 || !(nan_probe == 0.0f)) return invalid();

    FLEET_QP_UNROLL for (int c = 0; c < N; ++c) {
        FLEET_QP_UNROLL for (int i = 0; i < N; ++i) w.J[c][i] = j0_[c][i];
        w.x[c] = u0[c];
        w.free[c] = 1.0f;
    }
    int it = 0;
    QpStatus status = (bad & 2) != 0 ? QpStatus::Infeasible : QpStatus::Optimal;

    // Warm start: the previous active set as equalities. Rows now dependent are left out;
    // negative multipliers are dropped (most negative first, re-solving each time) until
    // (x, lam >= 0) is a valid dual-feasible start for the loop below.
    if (warm != 0u && status == QpStatus::Optimal) {
        for (int i = 0; i < rows && w.q < N; ++i) {
            if (((warm >> static_cast<unsigned>(i)) & 1u) == 0u || w.sc[i] == 0.0f) continue;
            float d[kN];
            w.project(p, i, d);
            float dd = 0.0f, d2 = 0.0f;
            FLEET_QP_UNROLL for (int k = 0; k < N; ++k) {
                dd += d[k] * d[k];
                d2 += w.free[k] * d[k] * d[k];
            }
            if (d2 > detail::kDepTol2 * dd) w.add(d, d2, i, 0.0f);
        }
        for (int pass = 0; pass <= N && w.q > 0; ++pass) {  // q drops at most
            float c[kN], v[kN];
            w.active_residual(p, u0, c);
            w.forward_solve(c, v);
            w.back_solve(v, w.lam);
            int worst = -1;
            float lam_min = 0.0f;
            FLEET_QP_UNROLL for (int j = 0; j < N; ++j) if (w.lam[j] < lam_min) lam_min = w.lam[j], worst = j;
            if (worst < 0) {
                w.step(v);
                break;
            }
            w.drop(worst);
            ++it;
        }
    }

    // Goldfarb-Idnani: (x, lam >= 0) is always the optimum with the active rows as equalities;
    // add the most violated row, dropping rows whose multiplier would turn negative on the way.
    // The scaled slacks s of all rows are computed once and then moved with x (s += t Ah z,
    // Ah z formed while the step length is still being divided out).
    //
    // u = u0 + steps carries an absolute error of a few eps |u|_max (the largest iterate), so
    // the violation tolerance scales with |u|_max. When that is large against |u| (the rows
    // cancel most of u0), or when H is ill-conditioned by correlation (Cholesky pivots lost to
    // cancellation: u0 and the steps are then not backward stable), the result is refined on
    // its active set from the original data, the slacks are recomputed at the refined point
    // with the tolerance back at |u|, and the loop goes on from there if a row now fails.
    float s[kMs];
    w.slacks(p, s);
    float xscale = 0.0f;
    FLEET_QP_UNROLL for (int k = 0; k < N; ++k) xscale = max_f(xscale, abs_f(u0[k]));
    for (int refines = 0;;) {
        const int it_round = it;
        while (status == QpStatus::Optimal) {  // every pass adds or drops, counted against kMaxIterations
            FLEET_QP_UNROLL for (int k = 0; k < N; ++k) xscale = max_f(xscale, abs_f(w.x[k]));
            // The most violated row beyond its tolerance. (A branch-free argmin measured slower:
            // with most rows satisfied the compare is well predicted.)
            const float tol_x = detail::kFeasTol * xscale;
            int pick = -1;
            float best = 0.0f;
            for (int i = 0; i < rows; ++i) {
                const float v = s[i] + tol_x + w.tg[i];  // < 0: violated (never for NaN)
                if (v < best) best = v, pick = i;
            }
            if (pick < 0) break;
            float s_pick = s[pick];

            float lam_p = 0.0f;  // multiplier of the row being added
            for (;;) {
                if (it >= kMaxIterations) {
                    status = QpStatus::IterationLimit;
                    break;
                }
                float d[kN], r[kN], z[kN];
                w.project(p, pick, d);
                float dd = 0.0f, d2 = 0.0f;
                FLEET_QP_UNROLL for (int k = 0; k < N; ++k) {
                    dd += d[k] * d[k];
                    d2 += w.free[k] * d[k] * d[k];
                }
                // Primal direction z = J2 d2 and the slack change per unit step.
                FLEET_QP_UNROLL for (int i = 0; i < N; ++i) z[i] = 0.0f;
                FLEET_QP_UNROLL for (int c = 0; c < N; ++c) {
                    const float dc = w.free[c] * d[c];
                    FLEET_QP_UNROLL for (int i = 0; i < N; ++i) z[i] += dc * w.J[c][i];
                }
                float ds[kMs];
                for (int i = 0; i < rows; ++i) ds[i] = 0.0f;
                FLEET_QP_UNROLL for (int k = 0; k < N; ++k)
                    for (int i = 0; i < rows; ++i) ds[i] += p.A(i, k) * z[k];
                w.back_solve(d, r);
                const bool dependent = !(d2 > detail::kDepTol2 * dd);  // also a zero row
                // Partial step t1 = min lam_j / r_j over r_j > 0 (compared without dividing): the
                // largest dual step keeping the active multipliers >= 0. For a dependent row r is
                // its combination of active rows; rounding-level r_j must not count as positive
                // there, or a contradictory pair would look feasible. (r_j = 0 for j >= q.)
                int l = -1;
                float lam_l = 0.0f, r_l = 1.0f;
                FLEET_QP_UNROLL for (int j = 0; j < N; ++j) {
                    const float rjj = r[j] * w.R[j][j];
                    const bool positive = r[j] > 0.0f && (!dependent || rjj * rjj > detail::kDepTol2 * dd);
                    if (positive && (l < 0 || w.lam[j] * r_l < lam_l * r[j])) l = j, lam_l = w.lam[j], r_l = r[j];
                }
                // Full step t2 = -slack / d2 puts x on the row (z^T a = d2); taken unless t1 < t2.
                const bool full = !dependent && (l < 0 || !(lam_l * d2 < -s_pick * r_l));
                if (dependent && l < 0) {  // no active row can give way: the rows contradict each other
                    status = QpStatus::Infeasible;
                    break;
                }
                const float t = full ? -s_pick / d2 : lam_l / r_l;
                if (!dependent) {
                    FLEET_QP_UNROLL for (int i = 0; i < N; ++i) w.x[i] += t * z[i];
                    for (int i = 0; i < rows; ++i) s[i] += t * (ds[i] * w.sc[i]);
                    s_pick += t * d2;
                }
                FLEET_QP_UNROLL for (int j = 0; j < N; ++j) w.lam[j] = detail::pos_part(w.lam[j] - t * r[j]);
                lam_p += t;
                ++it;
                if (full) {
                    w.add(d, d2, pick, lam_p);
                    break;
                }
                w.drop(l);
            }
        }

        if (status != QpStatus::Optimal) break;
        if (refines > 0 && it == it_round) break;  // the refined point holds
        float xmax = 0.0f;
        FLEET_QP_UNROLL for (int k = 0; k < N; ++k) xmax = max_f(xmax, abs_f(w.x[k]));
        const bool drifted = w.q > 0 && xscale > detail::kRefineRatio * xmax;
        if (refines == detail::kMaxRefines || !(drifted || h_ill_)) break;
        w.refine(p, h_ill_);
        ++refines;
        w.slacks(p, s);
        xscale = 0.0f;
        FLEET_QP_UNROLL for (int k = 0; k < N; ++k) xscale = max_f(xscale, abs_f(w.x[k]));
    }

    // Report; a non-finite result (only when float overflows on extreme finite data) is
    // InvalidInput with u = 0, never NaN.
    float probe = 0.0f;
    float lam_out[kN];
    FLEET_QP_UNROLL for (int j = 0; j < N; ++j) {
        lam_out[j] = j < w.q ? w.lam[j] * w.sc[w.act[j]] : 0.0f;
        probe += (w.x[j] - w.x[j]) + (lam_out[j] - lam_out[j]);
    }
    if (!(probe == 0.0f)) return invalid();
    FLEET_QP_UNROLL for (int k = 0; k < N; ++k) out.u(k) = w.x[k];
    out.lambda.setZero();
    for (int j = 0; j < w.q; ++j) out.lambda(w.act[j]) = lam_out[j];
    out.active_mask = w.mask;
    out.active_count = static_cast<std::uint8_t>(w.q);
    out.iterations = static_cast<std::uint8_t>(it);
    out.status = status;
    if (status == QpStatus::Optimal) {
        warm_mask_ = w.mask;
        warm_rows_ = rows;
    }
    return status;
}

}  // namespace fleet::planner::qp

#undef FLEET_QP_UNROLL
#undef FLEET_QP_INLINE
