#pragma once
// DiagonalQp3<M>: the UGV's QP (paper eq. 21-22) when N = 3 and H is diagonal,
//
//     minimise   1/2 u'Hu + f'u        H = diag(h), h > 0
//     subject to a_i'u >= b_i          rows i = 0 .. rows-1
//
// as a nearest-point problem: with v = H^{1/2} u it is the projection of v0 = -H^{-1/2} f
// onto the polyhedron of the unit-normal rows n_i.v >= c_i. The Goldfarb-Idnani dual active
// set (the general solver's method) then has a closed form for every active set of one, two
// or three rows: a plane, the line of two planes (a cross product) or their vertex (Cramer's
// rule). Everything else (H not diagonal, invalid input, infeasible rows, the iteration
// bound) goes to DenseQp<3, M>, so the status and the fallback u are the general solver's.
//
// Bounds lo <= u <= hi (QpBoxProblem3: the UGV's velocity and rate boxes, delta >= 0) are
// coordinate planes in v, unit normals +-e_k: no scaling, and their slacks are v_k - c; they
// take part in the active set like any row. Their fallback is DenseQp<3, M + 6> with the
// finite bounds as rows. README.md in this folder has the method, the tolerances and the
// measured figures.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <Eigen/Core>

#include "dense_qp.hpp"

namespace fleet::planner::qp {

/// A QpProblem<3, M> with bounds on the variables besides its rows: lo_k <= u_k <= hi_k, -inf /
/// +inf where there is none.
template <int M>
struct QpBoxProblem3 : QpProblem<3, M> {
    Eigen::Matrix<float, 3, 1> lo = Eigen::Matrix<float, 3, 1>::Constant(-std::numeric_limits<float>::infinity());
    Eigen::Matrix<float, 3, 1> hi = Eigen::Matrix<float, 3, 1>::Constant(std::numeric_limits<float>::infinity());
};

/// QpSolution<3, M> with the bounds' multipliers: lambda and active_mask are the rows',
/// active_count and iterations count bounds too.
template <int M>
struct QpBoxSolution3 : QpSolution<3, M> {
    Eigen::Matrix<float, 3, 1> lambda_lo = Eigen::Matrix<float, 3, 1>::Zero();  ///< >= 0, of u_k >= lo_k
    Eigen::Matrix<float, 3, 1> lambda_hi = Eigen::Matrix<float, 3, 1>::Zero();  ///< >= 0, of u_k <= hi_k
    std::uint8_t bound_mask = 0;  ///< bit k: u_k = lo_k active; bit 3 + k: u_k = hi_k active
};

/// Which solver produced the last result.
enum class QpPath : std::uint8_t {
    Diagonal = 0,  ///< the closed-form special case (always Optimal)
    General = 1,   ///< DenseQp<3, M>: H not diagonal, or not Optimal
};

template <int M>
class DiagonalQp3 {
public:
    /// The general solver's bound; the special case counts its adds and drops against it.
    static constexpr int kMaxIterations = DenseQp<3, M>::kMaxIterations;

    /// Same contract as DenseQp<3, M>::solve. Warm-starts from the previous Optimal solve's
    /// active set when `warm_start` and p has the same rows count.
    QpStatus solve(const QpProblem<3, M>& p, QpSolution<3, M>& out, bool warm_start = true);
    /// The same with bounds (M <= 26). Invalid input includes a NaN bound and lo_k = +inf or
    /// hi_k = -inf (an infinite row); lo_k > hi_k is infeasible. The fallback is DenseQp<3, M + 6>.
    QpStatus solve(const QpBoxProblem3<M>& p, QpBoxSolution3<M>& out, bool warm_start = true);

    /// Forgets the warm-start set (of both paths).
    void reset() {
        warm_count_ = 0;
        general_.reset();
        general_box_.reset();
    }

    /// Checks H ahead of the first solve (and factors it for the general path); false when H
    /// is not positive definite.
    bool prepare(const Eigen::Matrix<float, 3, 3>& H) {
        set_h(H);
        return general_.prepare(H) && general_box_.prepare(H);
    }

    /// Cold solves, and warm ones from a single row, run a straight-line path first (the
    /// active-set loop's arithmetic for its common course: up to three full steps, or the warm
    /// row kept, no drop, at most one refinement) and the loop from where it ends; off runs
    /// every solve through the loop, which tests compare the path with.
    void set_straight_line(bool on) { straight_line_ = on; }
    /// Solves the straight-line path finished since construction (monotonic).
    std::uint32_t straight_line_solves() const { return straight_line_solves_; }

    QpPath last_path() const { return last_path_; }
    /// Solves handed to the general solver since construction (monotonic).
    std::uint32_t general_solves() const { return general_solves_; }

private:
    static constexpr std::size_t kMs = static_cast<std::size_t>(M > 0 ? M : 1);
    /// The box fallback's rows: the general rows and one per finite bound.
    static constexpr int kBoxRows = M + 6 <= 32 ? M + 6 : 32;
    struct Work;  // one solve's scaled rows and active set (diagonal_qp3_work.hpp)
    /// Whether a solve of this problem type has bounds.
    template <class Problem>
    static constexpr bool kBoxed = std::is_same_v<Problem, QpBoxProblem3<M>>;

    /// Takes H when it is bit-for-bit new: diagonal with finite positive entries, or not.
    void set_h(const Eigen::Matrix<float, 3, 3>& H);
    /// The special case (Problem: QpProblem<3, M> with QpSolution<3, M>, or QpBoxProblem3<M>
    /// with QpBoxSolution3<M>); false when it does not apply or cannot certify an optimum.
    template <class Problem, class Solution>
    bool solve_diagonal(const Problem& p, Solution& out, bool warm_start);
    /// Writes out (a box solution's bound fields too) from the work's active set and keeps it
    /// for a warm start; false when the result is not finite.
    template <class Solution>
    bool report(const Work& w, int it, int rows, Solution& out);
    /// Records which path the solve took (and counts a fallback); true for the special case.
    bool took_diagonal(bool diagonal) {
        last_path_ = diagonal ? QpPath::Diagonal : QpPath::General;
        if (!diagonal) {
            ++general_solves_;
            warm_count_ = 0;
        }
        return diagonal;
    }
    /// The box solve's fallback: DenseQp<3, M + 6> with the finite (or NaN) bounds as rows.
    QpStatus solve_box_general(const QpBoxProblem3<M>& p, QpBoxSolution3<M>& out, bool warm_start);

    DenseQp<3, M> general_;
    DenseQp<3, kBoxRows> general_box_;
    QpProblem<3, kBoxRows> box_rows_;  ///< the fallback's problem (built there only)
    QpSolution<3, kBoxRows> box_out_;
    bool h_cached_ = false;
    bool h_diagonal_ = false;
    float h_cache_[9] = {};  ///< the H (bit for bit) the flags below belong to
    float inv_sqrt_h_[3] = {};  ///< 1 / sqrt(h_k): u = v / sqrt(h)
    float sqrt_h_[3] = {};      ///< sqrt(h_k): a bound lo_k on u_k is lo_k sqrt(h_k) on v_k
    int warm_rows_[3] = {};     ///< active rows of the last Optimal special-case solve
    int warm_count_ = 0;
    int warm_p_rows_ = -1;      ///< its p.rows: a different count means a different problem
    bool warm_boxed_ = false;   ///< whether it was a box solve (a plain solve has no bounds)
    QpPath last_path_ = QpPath::General;
    std::uint32_t general_solves_ = 0;
    bool straight_line_ = true;
    std::uint32_t straight_line_solves_ = 0;
};

}  // namespace fleet::planner::qp

#include "diagonal_qp3_impl.hpp"
