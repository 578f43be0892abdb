#pragma once
// DiagonalQp3<M>::solve: the rows scaled, the straight-line course or the warm start, the
// Goldfarb-Idnani loop with its refinement rounds, and the report or the handover to
// DenseQp<3, M>. The steps themselves are Work's (diagonal_qp3_work.hpp). Included by
// diagonal_qp3.hpp only; README.md in this folder has the method and tolerances.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "diagonal_qp3.hpp"
#include "diagonal_qp3_work.hpp"

namespace fleet::planner::qp {

template <int M>
void DiagonalQp3<M>::set_h(const Eigen::Matrix<float, 3, 3>& H) {
    if (h_cached_ && diagonal_detail::same_bits9(h_cache_, H.data())) return;
    std::memcpy(h_cache_, H.data(), sizeof h_cache_);
    h_cached_ = true;
    bool diagonal = true;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            if (r != c && H(r, c) != 0.0f) diagonal = false;
    FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) {
        const float h = H(k, k);
        // finite, positive, and 1 / sqrt(h) neither zero nor infinite
        const bool normal = h >= std::numeric_limits<float>::min() && h <= std::numeric_limits<float>::max();
        if (!normal) diagonal = false;
    }
    h_diagonal_ = diagonal;
    if (diagonal)
        for (int k = 0; k < 3; ++k) {
            sqrt_h_[k] = std::sqrt(H(k, k));
            inv_sqrt_h_[k] = 1.0f / sqrt_h_[k];
        }
}

template <int M>
template <class Problem, class Solution>
bool DiagonalQp3<M>::solve_diagonal(const Problem& p, Solution& out, bool warm_start) {
    constexpr bool boxed = kBoxed<Problem>;
    using namespace diagonal_detail;
    const int rows = p.rows;
    if (rows < 0 || rows > M) return false;
    set_h(p.H);
    if (!h_diagonal_) return false;

    Work w;
    w.loop = kRowLoop ? M : rows;
    // Scaled unit rows. A zero row gets n = 0 and c = b / sqrt(FLT_MIN): a satisfied row when
    // b <= 0, and when b > 0 a violated one that no active row can give way to, which sends
    // the solve to the general solver (it reports the infeasibility). The FLT_MIN changes no
    // 1 / |m_i| of a row longer than ~1e-15. NaN or inf in a used row, and an overflow of
    // |m_i|^2 or c_i, also go there (x * 0 is 0 for finite x only). Rows past p.rows (read
    // only when the loop runs over all M) get n = 0, c = 0 and tol = +inf: never violated.
    // Branch-free and without float reductions, so that a compiler vectorises it.
    const float* a0 = p.A.data();
    const float* a1 = a0 + M;
    const float* a2 = a1 + M;
    const float* bp = p.b.data();
    const float is0 = inv_sqrt_h_[0], is1 = inv_sqrt_h_[1], is2 = inv_sqrt_h_[2];
    std::int32_t bad = 0;
#if defined(__SSE2__)
    if constexpr (kSseRows<M>)
        bad = scale_rows4<M>(a0, a1, a2, bp, rows, inv_sqrt_h_, w.n0, w.n1, w.n2, w.c, w.tol, w.il, w.nsq, w.inv_nsq) ? 1 : 0;
    else
#endif
    for (int i = 0; i < (kRowLoop ? M : rows); ++i) {
        const std::int32_t keep = -static_cast<std::int32_t>(i < rows);  // all ones: a used row
        const float m0 = a0[i] * is0, m1 = a1[i] * is1, m2 = a2[i] * is2;
        const float len2 = m0 * m0 + m1 * m1 + m2 * m2 + std::numeric_limits<float>::min();
        const float il = 1.0f / std::sqrt(len2);
        const float ci = bp[i] * il;
        bad |= keep & static_cast<std::int32_t>((len2 + ci) * 0.0f != 0.0f);
        w.il[i] = il;
        w.n0[i] = masked(m0 * il, keep);
        w.n1[i] = masked(m1 * il, keep);
        w.n2[i] = masked(m2 * il, keep);
        w.c[i] = masked(ci, keep);
        w.tol[i] = masked(detail::kFeasTol * std::fabs(ci), keep) + masked(detail::kInf, ~keep);
    }
    if (bad != 0) return false;
    if constexpr (boxed)
        if (w.set_bounds(p.lo.data(), p.hi.data(), sqrt_h_)) return false;
    float probe = 0.0f;
    FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) {
        w.v0[k] = -(p.f(k) * inv_sqrt_h_[k]);  // -f / sqrt(h)
        probe += w.v0[k] - w.v0[k];
        w.v[k] = w.v0[k];
        w.vmax = detail::max_f(w.vmax, std::fabs(w.v0[k]));
    }
    if (!(probe == 0.0f)) return false;

    int it = 0;
    constexpr int it_max = boxed ? DenseQp<3, kBoxRows>::kMaxIterations : kMaxIterations;
    const bool warm = warm_start && warm_p_rows_ == rows && warm_count_ > 0 && warm_boxed_ == boxed;
    if (!warm && straight_line_ && w.straight_line(it)) {
        if (!report(w, it, rows, out)) return false;
        ++straight_line_solves_;
        return true;
    }
    // Warm start: the previous active set as equalities (rows now dependent left out), the
    // most negative multiplier dropped until all are >= 0: a dual-feasible start. One row
    // (the UGV's common case) in straight-line code.
    if (warm && warm_count_ == 1 && straight_line_) {
        if (w.warm_line(warm_rows_[0], it)) {
            if (!report(w, it, rows, out)) return false;
            ++straight_line_solves_;
            return true;
        }
    } else if (warm) {
        for (int j = 0; j < warm_count_; ++j) {
            const int i = warm_rows_[j];
            float m[3], z[3], r[3], zz;
            w.row(i, m);
            w.direction(m, z, zz, r);
            if (zz > detail::kDepTol2 && w.c[i] > -detail::kInf) w.add(i, 0.0f);  // not a bound now absent
        }
        while (w.q > 0) {
            const int worst = w.equality_optimum();
            if (worst < 0) break;
            w.drop(worst);
            ++it;
        }
        if (w.q == 0)
            FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) w.v[k] = w.v0[k];
    }

    // Goldfarb-Idnani: (v, lam >= 0) is always the optimum with the active rows as
    // equalities; add the most violated row, dropping rows whose multiplier would turn
    // negative on the way. When the iterates were much larger than the result (the rows
    // undid most of v0), the result is refined on its active set and the rows are checked
    // again with the tolerance back at |v|; the loop goes on if one now fails (the general
    // solver's rule).
    for (int refines = w.refines;;) {
        const int it_round = it;
        for (int pick; (pick = w.slacks_and_pick()) >= 0;) {
            float m[3];
            w.row(pick, m);
            float s_pick = w.s[pick];
            float lam_p = 0.0f;
            for (;;) {
                if (it >= it_max) return false;
                float z[3], r[3], zz;
                w.direction(m, z, zz, r);
                const bool dependent = !(zz > detail::kDepTol2);
                // Partial step: the largest dual step keeping the active multipliers >= 0
                // (compared without dividing). For a dependent row, rounding-level r_j must not
                // count.
                int l = -1;
                float lam_l = 0.0f, r_l = 1.0f;
                const float r_min = dependent ? detail::kDepTol : 0.0f;
                for (int j = 0; j < w.q; ++j) {
                    if (r[j] > r_min && (l < 0 || w.lam[j] * r_l < lam_l * r[j]))
                        l = j, lam_l = w.lam[j], r_l = r[j];
                }
                if (dependent && l < 0) return false;  // the rows contradict each other: infeasible
                // Full step -s / |z|^2 puts v on the row; taken unless the partial one is
                // shorter.
                const bool full = !dependent && (l < 0 || !(lam_l * zz < -s_pick * r_l));
                const float t = full ? (w.q == 0 ? -s_pick * w.inv_zz0(pick, zz) : -s_pick / zz) : lam_l / r_l;
                if (!dependent)
                    FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) w.v[k] += t * z[k];
                for (int j = 0; j < w.q; ++j) w.lam[j] = detail::pos_part(w.lam[j] - t * r[j]);
                lam_p += t;
                ++it;
                if (full) {
                    w.add(pick, lam_p);
                    break;
                }
                w.drop(l);
                s_pick = dot3(m, w.v) - w.c[pick];
            }
        }
        if (refines > 0 && it == it_round) break;  // the refined point holds
        // refined also after drops: their partial steps' rounding stays in v otherwise
        if (refines == detail::kMaxRefines || !(w.q > 0 && (w.drifted() || (refines == 0 && w.drops > 0)))) break;
        w.refine();
        ++refines;
    }

    return report(w, it, rows, out);
}

template <int M>
template <class Solution>
FLEET_DIAG_QP_INLINE bool DiagonalQp3<M>::report(const Work& w, int it, int rows, Solution& out) {
    constexpr bool boxed = std::is_same_v<Solution, QpBoxSolution3<M>>;
    // Written as it is computed; a non-finite result (float overflow on extreme finite data)
    // then goes to the general solver, which writes every field of out again and says so.
    out.lambda.setZero();
    std::uint32_t mask = 0;
    unsigned bound_mask = 0;
    float bound_lambda[6] = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    float probe_lambda = 0.0f;
    for (int j = 0; j < w.q; ++j) {
        const int i = w.act[j];
        const float l = w.lam[j] * w.il[i];
        probe_lambda += l - l;
        if (!boxed || i < Work::kLo) {
            out.lambda(i) = l;
            mask |= 1u << static_cast<unsigned>(i);
        } else {  // a bound: lo_k at kLo + k, hi_k at kHi + k
            const int k = i < Work::kHi ? i - Work::kLo : 3 + i - Work::kHi;
            bound_lambda[k] = l;
            bound_mask |= 1u << static_cast<unsigned>(k);
        }
        warm_rows_[j] = i;
    }
    float u[3];
    FLEET_DIAG_QP_UNROLL for (int k = 0; k < 3; ++k) {
        u[k] = w.v[k] * inv_sqrt_h_[k];
        out.u(k) = u[k];
    }
    // x - x is 0 for finite x only; summed as a tree (the check is the end of every solve's chain)
    const float probe = ((u[0] - u[0]) + (u[1] - u[1])) + ((u[2] - u[2]) + probe_lambda);
    if (!(probe == 0.0f)) return false;
    out.active_mask = mask;
    out.active_count = static_cast<std::uint8_t>(w.q);
    out.iterations = static_cast<std::uint8_t>(it);
    out.status = QpStatus::Optimal;
    if constexpr (boxed) {
        for (int k = 0; k < 3; ++k) {
            out.lambda_lo(k) = bound_lambda[k];
            out.lambda_hi(k) = bound_lambda[3 + k];
        }
        out.bound_mask = static_cast<std::uint8_t>(bound_mask);
    }
    warm_count_ = w.q;
    warm_p_rows_ = rows;
    warm_boxed_ = boxed;
    return true;
}

template <int M>
QpStatus DiagonalQp3<M>::solve(const QpProblem<3, M>& p, QpSolution<3, M>& out, bool warm_start) {
    if (took_diagonal(solve_diagonal(p, out, warm_start))) return QpStatus::Optimal;
    return general_.solve(p, out, warm_start);
}

template <int M>
QpStatus DiagonalQp3<M>::solve(const QpBoxProblem3<M>& p, QpBoxSolution3<M>& out, bool warm_start) {
    static_assert(M + 6 <= 32, "a box solve's fallback holds the rows and the 6 bounds");
    if (took_diagonal(solve_diagonal(p, out, warm_start))) return QpStatus::Optimal;
    return solve_box_general(p, out, warm_start);
}

template <int M>
QpStatus DiagonalQp3<M>::solve_box_general(const QpBoxProblem3<M>& p, QpBoxSolution3<M>& out, bool warm_start) {
    // The rows as they are, then a row e_k u >= lo_k for each lo_k that is not -inf and
    // -e_k u >= -hi_k for each hi_k that is not +inf (NaN included: the solver rejects it).
    const int rows = p.rows < 0 || p.rows > M ? -1 : p.rows;
    QpProblem<3, kBoxRows>& g = box_rows_;
    g.H = p.H;
    g.f = p.f;
    g.A.setZero();
    g.b.setZero();
    int r = 0;
    for (; r < rows; ++r) {
        g.A.row(r) = p.A.row(r);
        g.b(r) = p.b(r);
    }
    int box_row_of[6];  // the row of bound k (lo 0..2, hi 3..5), -1: none
    for (int k = 0; k < 6; ++k) {
        const bool lo = k < 3;
        const int axis = lo ? k : k - 3;
        const float bound = lo ? p.lo(axis) : p.hi(axis);
        box_row_of[k] = -1;
        if (rows < 0 || bound == (lo ? -detail::kInf : detail::kInf)) continue;
        box_row_of[k] = r;
        g.A(r, axis) = lo ? 1.0f : -1.0f;
        g.b(r) = lo ? bound : -bound;
        ++r;
    }
    g.rows = rows < 0 ? kBoxRows + 1 : r;  // rows out of range stay invalid input
    const QpStatus status = general_box_.solve(g, box_out_, warm_start);
    out.u = box_out_.u;
    out.status = status;
    out.iterations = box_out_.iterations;
    out.active_count = box_out_.active_count;
    out.lambda.setZero();
    for (int i = 0; i < (rows > 0 ? rows : 0); ++i) out.lambda(i) = box_out_.lambda(i);
    out.active_mask = box_out_.active_mask & ((1u << static_cast<unsigned>(rows > 0 ? rows : 0)) - 1u);  // rows <= 26
    out.bound_mask = 0;
    for (int k = 0; k < 6; ++k) {
        const int i = box_row_of[k];
        const float l = i < 0 ? 0.0f : box_out_.lambda(i);
        (k < 3 ? out.lambda_lo(k) : out.lambda_hi(k - 3)) = l;
        if (i >= 0 && (box_out_.active_mask >> static_cast<unsigned>(i) & 1u) != 0u)
            out.bound_mask = static_cast<std::uint8_t>(out.bound_mask | (1u << static_cast<unsigned>(k)));
    }
    return status;
}

}  // namespace fleet::planner::qp

#undef FLEET_DIAG_QP_UNROLL
#undef FLEET_DIAG_QP_INLINE
