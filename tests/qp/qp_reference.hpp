#pragma once
// Independent double-precision reference for the strictly convex QP
//
//     minimise   J(u) = 1/2 u'Hu + f'u      H symmetric positive definite (n x n)
//     subject to a_i'u >= b_i                i = 0 .. m-1
//
// written from the optimality conditions alone (it shares no code with the firmware solver):
//
//  * solve_by_enumeration(): every subset S of the rows with |S| <= n whose rows are
//    linearly independent is tried as the active set. The equality-constrained problem
//    (KKT system  Hu + f = A_S' lambda_S,  A_S u = b_S) is solved through the Schur
//    complement with H = L L':  W = L^-1 A_S',  (W'W) lambda_S = b_S + W' L^-1 f,
//    u = L^-T (W lambda_S - L^-1 f). A candidate is kept when it is primal feasible
//    (every row within kPrimalTol, scaled as in kkt_residuals) and dual feasible
//    (lambda_S >= -kDualTol (1 + |lambda|_inf)). Any such candidate is a KKT point, hence the
//    optimum; the one with the smallest objective is returned. With linearly dependent
//    (degenerate) active rows the multipliers are not unique but u is, and some independent
//    subset of the active rows carries a valid multiplier (conic Caratheodory), so skipping
//    dependent subsets loses nothing. No candidate: the constraints admit no u (Infeasible).
//    Cost: sum_{k<=n} C(m, k) small solves; meant for n <= 4.
//
//  * kkt_residuals(): the four KKT residuals of any (u, lambda), each divided by the
//    magnitude of the terms it is made of, so that a float solver is measured against what
//    float arithmetic on that data can reach (all norms are max-abs):
//      stationarity     max_j |(Hu + f - A'lambda)_j|  /  (1 + max_j t_j),
//                       t_j = sum_k |H_jk u_k| + |f_j| + sum_i |A_ij lambda_i|
//      primal           max_i max(0, b_i - a_i'u)       /  (1 + s_i),
//                       s_i = sum_k |A_ik u_k| + |b_i|           (per row)
//      dual             max_i max(0, -lambda_i)         /  (1 + |lambda|_inf)
//      complementarity  max_i |lambda_i| |a_i'u - b_i|  /  ((1 + |lambda|_inf) (1 + s_i))
//
// Storage is row-major std::vector<double>; the reference allocates freely (never call it
// inside an AllocationWindow).
#include <cstdint>
#include <string>
#include <vector>

namespace fleet::test::qp_reference {

constexpr double kPrimalTol = 1e-9;  ///< scaled primal tolerance of a candidate
constexpr double kDualTol = 1e-9;    ///< scaled dual tolerance of a candidate
/// A subset is treated as linearly dependent when the Gram-Schmidt remainder of one of its
/// rows (in the H^-1 metric) is below this fraction of the row's norm.
constexpr double kRankTol = 1e-7;

struct Problem {
    int n = 0;
    int m = 0;
    std::vector<double> H;  ///< n x n, row-major
    std::vector<double> f;  ///< n
    std::vector<double> A;  ///< m x n, row-major
    std::vector<double> b;  ///< m

    Problem() = default;
    Problem(int n_, int m_);
    double& h(int i, int j) { return H[static_cast<std::size_t>(i * n + j)]; }
    double h(int i, int j) const { return H[static_cast<std::size_t>(i * n + j)]; }
    double& a(int i, int j) { return A[static_cast<std::size_t>(i * n + j)]; }
    double a(int i, int j) const { return A[static_cast<std::size_t>(i * n + j)]; }
};

enum class Status { Optimal, Infeasible, NotConvex };

struct Solution {
    Status status = Status::NotConvex;
    std::vector<double> u;       ///< n (empty unless Optimal)
    std::vector<double> lambda;  ///< m (empty unless Optimal)
    double objective = 0.0;
    std::uint32_t active_set = 0;    ///< the subset S the optimum was found with (bit i = row i)
    std::uint64_t subsets_tried = 0;  ///< subsets whose KKT system was solved
    int candidates = 0;              ///< KKT points found (all the same u up to tolerance)
    /// Smallest condition number, over the KKT points found, of their active rows (each row
    /// normalised; 1 for an empty set): how strongly a small constraint error moves u.
    double basis_cond = 1.0;
};

/// Exhaustive active-set enumeration (see above). NotConvex when H is not positive definite.
Solution solve_by_enumeration(const Problem& p);

/// Number of subsets of size <= k of m rows (the enumeration's work).
std::uint64_t subsets_up_to(int m, int k);

struct Residuals {
    double stationarity = 0.0;
    double primal = 0.0;
    double dual = 0.0;
    double complementarity = 0.0;
    double max() const;
};

/// Scaled KKT residuals of (u, lambda) for p (see above). u has n entries, lambda m.
Residuals kkt_residuals(const Problem& p, const double* u, const double* lambda);

/// J(u) = 1/2 u'Hu + f'u.
double objective(const Problem& p, const double* u);
/// 1 + 1/2 sum_jk |u_j H_jk u_k| + sum_j |f_j u_j|: the magnitude of the terms of J(u).
double objective_scale(const Problem& p, const double* u);
/// Largest row violation max(0, b_i - a_i'u), unscaled.
double max_violation(const Problem& p, const double* u);

/// Cholesky H = L L' of the n x n matrix; false when H is not (numerically) positive definite.
bool cholesky(const std::vector<double>& H, int n, std::vector<double>& L);
/// Unconstrained minimiser -H^-1 f (H positive definite).
std::vector<double> unconstrained_minimiser(const Problem& p);
/// Condition number of the rows `set` of A, each normalised (1 for an empty set).
double row_condition(const Problem& p, std::uint32_t set);
/// Eigenvalue extremes of symmetric H (Jacobi rotations): {min, max}.
void symmetric_eigen_range(const std::vector<double>& H, int n, double& lo, double& hi);

/// The problem in a readable one-line-per-matrix form (%.9g, enough to rebuild floats).
std::string describe(const Problem& p);
std::string describe_vector(const double* v, int count);

}  // namespace fleet::test::qp_reference
