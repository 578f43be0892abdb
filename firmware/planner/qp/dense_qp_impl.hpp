#pragma once
// DenseQp<N, M>::solve: Goldfarb-Idnani dual active set (Goldfarb & Idnani 1983, the
// quadprog formulation), in float with plain arrays. Included by dense_qp.hpp only; see
// README.md in this folder for the method, tolerances and the warm start.
//
// Notation: H = L L^T, J = L^{-T} Q with Q orthogonal, active normals N_A = A(act, :)^T and
// L^{-1} N_A = Q1 R (R upper triangular q x q). Then for the active set as equalities
//   w = R^{-T} (b_A - N_A^T u0),  lambda_A = R^{-1} w,  u = u0 + J1 w    (u0 = -H^{-1} f)
// and the first q columns of J span H^{-1} N_A while the others (J2) span its H-orthogonal
// complement, so z = J2 J2^T a is the primal step that moves row a and keeps the active rows.
#include <cmath>
#include <cstdint>
#include <limits>

#include "dense_qp.hpp"

namespace fleet::planner::qp {

namespace detail {
constexpr float kInf = std::numeric_limits<float>::infinity();
/// Row i counts as violated when a_i u - b_i < -kFeasTol (|a_i|_1 |u|_inf + |b_i|): a few
/// float ulps of the terms the slack is made of, so rounding never re-adds a satisfied row.
constexpr float kFeasTol = 1.0e-6f;
/// A row is linearly dependent on the active set when its part outside their span is below
/// kDepTol of its length, both measured in the H^{-1} metric (|J2^T a| vs |J^T a|).
constexpr float kDepTol = 1.0e-5f;
constexpr float kDepTol2 = kDepTol * kDepTol;
/// Cholesky pivot j must keep this fraction of H_jj: H numerically singular is rejected.
constexpr float kPivotTol = 1.0e-6f;

inline float abs_f(float v) { return v < 0.0f ? -v : v; }
}  // namespace detail

template <int N, int M>
struct DenseQp<N, M>::Work {
    // Rows are used scaled by sc[i] = 1 / |a_i|_1, so slacks, multipliers and tolerances do
    // not depend on how a row is scaled and sums of squares of normals cannot overflow.
    const QpProblem<N, M>& p;
    const float* sc;
    float J[kN][kN];  ///< J[c][i] = J(i, c): column c of L^{-T} Q
    float R[kN][kN];  ///< R[c][r] = R(r, c), upper triangular, first q columns in use
    float x[kN];      ///< current iterate u
    float lam[kN];    ///< multipliers of the active (scaled) rows, in the order of act
    int act[kN];      ///< active rows, in the order of R's columns
    int q = 0;
    std::uint32_t mask = 0;

    Work(const QpProblem<N, M>& problem, const float* scale) : p(problem), sc(scale) {}

    /// Scaled slack of row i at v.
    float slack(int i, const float* v) const {
        float s = -p.b(i);
        for (int k = 0; k < N; ++k) s += p.A(i, k) * v[k];
        return s * sc[i];
    }

    /// d = J^T a_row (scaled), the row's normal in the current basis.
    void project(int row, float* d) const {
        float a[kN];
        for (int k = 0; k < N; ++k) a[k] = p.A(row, k) * sc[row];
        for (int c = 0; c < N; ++c) {
            float s = 0.0f;
            for (int k = 0; k < N; ++k) s += J[c][k] * a[k];
            d[c] = s;
        }
    }

    /// r = R^{-1} d[0..q): how the active multipliers change per unit multiplier of the new row.
    void back_solve(const float* d, float* r) const {
        for (int j = q - 1; j >= 0; --j) {
            float s = d[j];
            for (int k = j + 1; k < q; ++k) s -= R[k][j] * r[k];
            r[j] = s / R[j][j];
        }
    }

    /// w = R^{-T} (-slack of the active rows at v): the H^{-1}-metric step coefficients that
    /// put v on every active row.
    void forward_solve(const float* v, float* w) const {
        for (int j = 0; j < q; ++j) {
            float s = -slack(act[j], v);
            for (int k = 0; k < j; ++k) s -= R[j][k] * w[k];
            w[j] = s / R[j][j];
        }
    }

    /// Appends row `row` with normal d = J^T a (d[q..N) not negligible): Givens rotations fold
    /// d[q..N) into d[q], applied to J's columns, and d[0..q] becomes R's new column.
    void add(float* d, int row, float lam_row) {
        for (int j = N - 1; j > q; --j) {
            const float h = std::sqrt(d[j - 1] * d[j - 1] + d[j] * d[j]);
            if (h == 0.0f) continue;
            const float inv = 1.0f / h;
            const float c = d[j - 1] * inv, s = d[j] * inv;
            d[j - 1] = h;
            d[j] = 0.0f;
            for (int i = 0; i < N; ++i) {
                const float a = J[j - 1][i], b = J[j][i];
                J[j - 1][i] = c * a + s * b;
                J[j][i] = c * b - s * a;
            }
        }
        for (int i = 0; i <= q; ++i) R[q][i] = d[i];
        act[q] = row;
        lam[q] = lam_row;
        mask |= 1u << static_cast<unsigned>(row);
        ++q;
    }

    /// Removes active entry l: R loses column l (upper Hessenberg from there), Givens on
    /// rows (j, j+1) restore the triangle and the same rotations keep J = L^{-T} Q.
    void drop(int l) {
        mask &= ~(1u << static_cast<unsigned>(act[l]));
        for (int c = l; c + 1 < q; ++c) {
            for (int i = 0; i <= c + 1; ++i) R[c][i] = R[c + 1][i];
            act[c] = act[c + 1];
            lam[c] = lam[c + 1];
        }
        --q;
        for (int j = l; j < q; ++j) {
            const float a0 = R[j][j], a1 = R[j][j + 1];
            const float h = std::sqrt(a0 * a0 + a1 * a1);
            if (h == 0.0f) continue;
            const float inv = 1.0f / h;
            const float c = a0 * inv, s = a1 * inv;
            R[j][j] = h;
            R[j][j + 1] = 0.0f;
            for (int k = j + 1; k < q; ++k) {
                const float u = R[k][j], v = R[k][j + 1];
                R[k][j] = c * u + s * v;
                R[k][j + 1] = c * v - s * u;
            }
            for (int i = 0; i < N; ++i) {
                const float u = J[j][i], v = J[j + 1][i];
                J[j][i] = c * u + s * v;
                J[j + 1][i] = c * v - s * u;
            }
        }
    }

    /// The equality-constrained optimum on the active set from u0: x and lam (may be < 0).
    void solve_active(const float* u0) {
        float w[kN];
        forward_solve(u0, w);
        back_solve(w, lam);
        for (int i = 0; i < N; ++i) x[i] = u0[i];
        for (int j = 0; j < q; ++j)
            for (int i = 0; i < N; ++i) x[i] += J[j][i] * w[j];
    }

    /// The same solve for the residual slacks at x, added to x and lam.
    void refine() {
        float w[kN], dl[kN];
        forward_solve(x, w);
        back_solve(w, dl);
        for (int j = 0; j < q; ++j) {
            for (int i = 0; i < N; ++i) x[i] += J[j][i] * w[j];
            lam[j] = lam[j] + dl[j] > 0.0f ? lam[j] + dl[j] : 0.0f;
        }
    }
};

template <int N, int M>
bool DenseQp<N, M>::factor(const Eigen::Matrix<float, N, N>& H) {
    if (h_cached_) {
        bool same = true;
        for (int k = 0; k < N * N; ++k) same &= H.data()[k] == h_cache_[k];
        if (same) return true;
    }
    h_cached_ = false;
    float L[kN][kN];  // L[i][j], lower triangle
    float inv[kN];   // 1 / L[j][j]
    for (int j = 0; j < N; ++j) {
        float piv = H(j, j);
        for (int k = 0; k < j; ++k) piv -= L[j][k] * L[j][k];
        // Fails for NaN, H_jj <= 0 and a pivot lost to cancellation (H singular in float).
        if (!(piv > detail::kPivotTol * H(j, j)) || !(piv > 0.0f)) return false;
        L[j][j] = std::sqrt(piv);
        inv[j] = 1.0f / L[j][j];
        for (int i = j + 1; i < N; ++i) {
            float s = 0.5f * (H(i, j) + H(j, i));  // u^T H u only sees the symmetric part
            for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
            L[i][j] = s * inv[j];
        }
    }
    // L^{-1} by forward substitution, stored transposed: j0_[c*N + r] = (L^{-T})(r, c) = (L^{-1})(c, r).
    for (int c = 0; c < N; ++c) {
        for (int r = 0; r < c; ++r) {
            float s = 0.0f;
            for (int k = r; k < c; ++k) s += L[c][k] * j0_[k * N + r];
            j0_[c * N + r] = -s * inv[c];
        }
        j0_[c * N + c] = inv[c];
        for (int r = c + 1; r < N; ++r) j0_[c * N + r] = 0.0f;
    }
    for (int k = 0; k < N * N; ++k) h_cache_[k] = H.data()[k];
    h_cached_ = true;
    return true;
}

template <int N, int M>
QpStatus DenseQp<N, M>::solve(const QpProblem<N, M>& p, QpSolution<N, M>& out, bool warm_start) {
    using detail::abs_f;
    out.u.setZero();
    out.lambda.setZero();
    out.active_mask = 0;
    out.active_count = 0;
    out.iterations = 0;
    out.status = QpStatus::InvalidInput;
    const int rows = p.rows;
    const std::uint32_t warm = (warm_start && rows == warm_rows_) ? warm_mask_ : 0u;
    warm_mask_ = 0;  // set again only by an Optimal solve
    if (rows < 0 || rows > M) return out.status;

    // Finiteness of everything used: v - v is 0 for finite v and NaN for NaN and +-inf.
    // Row scales on the way; a zero row is satisfied (b <= 0) or contradicts itself (b > 0).
    float nan_probe = 0.0f;
    float sc[kM];  // 1 / |a_i|_1, 0 for a zero row
    bool zero_row_violated = false;
    for (int k = 0; k < N * N; ++k) nan_probe += p.H.data()[k] - p.H.data()[k];
    for (int k = 0; k < N; ++k) nan_probe += p.f(k) - p.f(k);
    for (int i = 0; i < rows; ++i) {
        float n1 = 0.0f;
        for (int k = 0; k < N; ++k) n1 += abs_f(p.A(i, k));
        nan_probe += (n1 - n1) + (p.b(i) - p.b(i));
        const bool zero = !(n1 >= std::numeric_limits<float>::min());
        sc[i] = zero ? 0.0f : 1.0f / n1;
        zero_row_violated |= zero && p.b(i) > 0.0f;
    }
    if (!(nan_probe == 0.0f) || !factor(p.H)) return out.status;

    // Unconstrained minimum u0 = -H^{-1} f = -J0 J0^T f.
    const float* j0 = j0_;
    float u0[kN];
    {
        float t[kN];
        for (int c = 0; c < N; ++c) {
            float s = 0.0f;
            for (int r = 0; r <= c; ++r) s += j0[c * N + r] * p.f(r);
            t[c] = s;
        }
        for (int r = 0; r < N; ++r) {
            float s = 0.0f;
            for (int c = r; c < N; ++c) s += j0[c * N + r] * t[c];
            u0[r] = -s;
        }
    }

    Work w(p, sc);
    for (int c = 0; c < N; ++c)
        for (int i = 0; i < N; ++i) w.J[c][i] = j0[c * N + i];
    for (int i = 0; i < N; ++i) w.x[i] = u0[i];
    int it = 0;
    QpStatus status = zero_row_violated ? QpStatus::Infeasible : QpStatus::Optimal;

    // Warm start: the previous active set as equalities. Rows now dependent are left out;
    // negative multipliers are dropped (most negative first, re-solving each time) until the
    // pair (x, lam >= 0) is a valid dual-feasible start for the loop below.
    if (warm != 0u && status == QpStatus::Optimal) {
        for (int i = 0; i < rows && w.q < N; ++i) {
            if (((warm >> static_cast<unsigned>(i)) & 1u) == 0u || sc[i] == 0.0f) continue;
            float d[kN];
            w.project(i, d);
            float dd = 0.0f, d2 = 0.0f;
            for (int k = 0; k < N; ++k) dd += d[k] * d[k];
            for (int k = w.q; k < N; ++k) d2 += d[k] * d[k];
            if (d2 > detail::kDepTol2 * dd) w.add(d, i, 0.0f);
        }
        for (int pass = 0; pass <= N; ++pass) {  // q drops at most, then one clean pass
            w.solve_active(u0);
            int worst = -1;
            float lam_min = 0.0f;
            for (int j = 0; j < w.q; ++j)
                if (w.lam[j] < lam_min) lam_min = w.lam[j], worst = j;
            if (worst < 0) break;
            w.drop(worst);
            ++it;
        }
    }

    // Goldfarb-Idnani: (x, lam >= 0) is always the optimum with the active rows as equalities;
    // add the most violated row, dropping rows whose multiplier would turn negative on the way.
    // x's rounding error scales with the largest iterate (x = u0 + steps), so does the tolerance.
    float xscale = 0.0f;
    for (int k = 0; k < N; ++k) xscale = abs_f(u0[k]) > xscale ? abs_f(u0[k]) : xscale;
    while (status == QpStatus::Optimal) {  // every pass adds or drops, counted against kMaxIterations
        for (int k = 0; k < N; ++k) xscale = abs_f(w.x[k]) > xscale ? abs_f(w.x[k]) : xscale;
        int pick = -1;
        float s_pick = 0.0f;
        for (int i = 0; i < rows; ++i) {
            const float s = w.slack(i, w.x);
            const float tol = detail::kFeasTol * (xscale + abs_f(p.b(i)) * sc[i]);
            // Violated, not active, and the most violated so far; a NaN slack never qualifies.
            if (s < -tol && s < s_pick && ((w.mask >> static_cast<unsigned>(i)) & 1u) == 0u) pick = i, s_pick = s;
        }
        if (pick < 0) break;

        float lam_p = 0.0f;  // multiplier of the row being added
        bool added = false;
        while (!added) {
            if (it >= kMaxIterations) {
                status = QpStatus::IterationLimit;
                break;
            }
            float d[kN], r[kN];
            w.project(pick, d);
            float dd = 0.0f, d2 = 0.0f;
            for (int k = 0; k < N; ++k) dd += d[k] * d[k];
            for (int k = w.q; k < N; ++k) d2 += d[k] * d[k];
            w.back_solve(d, r);
            const bool dependent = !(d2 > detail::kDepTol2 * dd);
            // Partial step t1: the largest dual step keeping the active multipliers >= 0.
            // For a dependent row r is its combination of active rows; rounding-level r_j must
            // not count as positive there, or an infeasible pair would look feasible.
            int l = -1;
            float t1 = detail::kInf;
            for (int j = 0; j < w.q; ++j) {
                const float rjj = r[j] * w.R[j][j];
                const bool positive = dependent ? (r[j] > 0.0f && rjj * rjj > detail::kDepTol2 * dd) : r[j] > 0.0f;
                if (positive && w.lam[j] / r[j] < t1) t1 = w.lam[j] / r[j], l = j;
            }
            if (dependent) {
                if (l < 0) {  // no active row can give way: the rows contradict each other
                    status = QpStatus::Infeasible;
                    break;
                }
                for (int j = 0; j < w.q; ++j) w.lam[j] = w.lam[j] - t1 * r[j] > 0.0f ? w.lam[j] - t1 * r[j] : 0.0f;
                lam_p += t1;
                w.drop(l);
                ++it;
                continue;
            }
            // Full step t2 makes the row's slack zero; z^T a = |d2|^2.
            const float t2 = -s_pick / d2;
            const bool full = !(l >= 0 && t1 < t2);
            const float t = full ? t2 : t1;
            for (int c = w.q; c < N; ++c) {
                const float tc = t * d[c];
                for (int i = 0; i < N; ++i) w.x[i] += tc * w.J[c][i];
            }
            for (int j = 0; j < w.q; ++j) w.lam[j] = w.lam[j] - t * r[j] > 0.0f ? w.lam[j] - t * r[j] : 0.0f;
            lam_p += t;
            ++it;
            if (full) {
                w.add(d, pick, lam_p);
                added = true;
            } else {
                s_pick += t * d2;
                w.drop(l);
            }
        }
    }

    // One step of iterative refinement on the active rows: x = u0 + steps carries an absolute
    // error of eps |u0|, large against |u| when the constraints cancel most of u0.
    if (status == QpStatus::Optimal && w.q > 0) w.refine();

    // Report; a non-finite result (only possible when float overflows on extreme finite
    // data) is InvalidInput with u = 0, never NaN.
    float probe = 0.0f;
    for (int k = 0; k < N; ++k) probe += w.x[k] - w.x[k];
    for (int j = 0; j < w.q; ++j) probe += w.lam[j] * sc[w.act[j]] - w.lam[j] * sc[w.act[j]];
    if (!(probe == 0.0f)) return out.status;
    for (int k = 0; k < N; ++k) out.u(k) = w.x[k];
    for (int j = 0; j < w.q; ++j) out.lambda(w.act[j]) = w.lam[j] * sc[w.act[j]];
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
