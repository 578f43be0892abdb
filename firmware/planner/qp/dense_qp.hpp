#pragma once
// Dense, fixed-size, allocation-free solver for strictly convex QPs (paper eq. 21-22):
//
//     minimise   1/2 u^T H u + f^T u      H symmetric positive definite (N x N)
//     subject to A u >= b                 rows 0 .. rows-1 of A (at most M)
//
// in float, with a finite deterministic iteration bound, warm start from the previous
// solve's active set, linearly dependent active constraints handled, and a status that
// says what happened. Never returns NaN: on failure u holds a defined fallback (see
// QpStatus) and the status says why.
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

namespace fleet::planner::qp {

enum class QpStatus : std::uint8_t {
    Optimal = 0,         ///< KKT point found: u optimal, lambda >= 0 the multipliers
    Infeasible = 1,      ///< the constraints admit no u; u = the last iterate (finite), lambda undefined
    IterationLimit = 2,  ///< bound reached; u = the last iterate (finite, may violate constraints)
    InvalidInput = 3,    ///< H not positive definite, NaN/inf in H, f, A or b, or rows > M; u = 0
};

constexpr const char* qp_status_name(QpStatus s) {
    switch (s) {
        case QpStatus::Optimal: return "optimal";
        case QpStatus::Infeasible: return "infeasible";
        case QpStatus::IterationLimit: return "iteration limit";
        case QpStatus::InvalidInput: return "invalid input";
    }
    return "unknown";
}

template <int N, int M>
struct QpProblem {
    static_assert(N >= 1 && N <= 8, "small dense problems only");
    static_assert(M >= 0 && M <= 32, "active set held in a 32-bit mask");
    Eigen::Matrix<float, N, N> H = Eigen::Matrix<float, N, N>::Identity();
    Eigen::Matrix<float, N, 1> f = Eigen::Matrix<float, N, 1>::Zero();
    Eigen::Matrix<float, M, N> A = Eigen::Matrix<float, M, N>::Zero();
    Eigen::Matrix<float, M, 1> b = Eigen::Matrix<float, M, 1>::Zero();
    int rows = M;  ///< rows of A and b in use (the rest are ignored)
};

template <int N, int M>
struct QpSolution {
    Eigen::Matrix<float, N, 1> u = Eigen::Matrix<float, N, 1>::Zero();
    Eigen::Matrix<float, M, 1> lambda = Eigen::Matrix<float, M, 1>::Zero();  ///< >= 0; 0 for inactive rows
    std::uint32_t active_mask = 0;  ///< bit i set when row i is active at the solution
    QpStatus status = QpStatus::InvalidInput;
    std::uint8_t iterations = 0;    ///< active-set changes (adds + drops)
    std::uint8_t active_count = 0;
};

/// Solver object: holds the warm-start active set between solves; no allocation ever.
template <int N, int M>
class DenseQp {
public:
    /// Finite iteration bound: every iteration adds or drops one row.
    static constexpr int kMaxIterations = 4 * (M + N) + 8;

    /// Solves p into out. Warm-starts from the previous solve's active set when
    /// `warm_start` and that set is still valid for p (same rows count); cold otherwise.
    /// Cost: O(N^3) factorisation + O(iterations * (N^2 + rows N)), rows = p.rows (not M).
    QpStatus solve(const QpProblem<N, M>& p, QpSolution<N, M>& out, bool warm_start = true);

    /// Forgets the warm-start set.
    void reset() { warm_mask_ = 0; }

    /// Factors H ahead of the first solve (a controller's fixed H, at configuration), so that
    /// solve() only compares it; false when H is not positive definite (solve() says so too).
    bool prepare(const Eigen::Matrix<float, N, N>& H) { return factor(H); }

private:
    static constexpr std::size_t kN = static_cast<std::size_t>(N);  // array extents
    static constexpr std::size_t kMs = static_cast<std::size_t>(M > 0 ? M : 1);
    struct Work;  // one solve's factors, row scales and working set, on the stack (dense_qp_impl.hpp)

    /// H = L L^T of the symmetric part of H into j0_ = L^{-T}; false when not positive definite.
    /// Skipped when H is bit-for-bit the last H that factored (a controller's H rarely changes).
    bool factor(const Eigen::Matrix<float, N, N>& H);

    std::uint32_t warm_mask_ = 0;  ///< active set of the last Optimal solve
    int warm_rows_ = -1;           ///< its p.rows: a different count means a different problem
    bool h_cached_ = false;
    bool h_ill_ = false;           ///< some Cholesky pivot of H lost most of H_jj (see solve)
    float h_cache_[kN * kN] = {};  ///< the H that j0_ belongs to (column-major)
    float j0_[kN][kN] = {};        ///< L^{-T}: j0_[c][r] = (L^{-T})(r, c), zero below the diagonal
    float hinv_[kN][kN] = {};      ///< H^{-1} = J0 J0^T
};

}  // namespace fleet::planner::qp

#include "dense_qp_impl.hpp"  // the template definitions: header-only, any N and M
