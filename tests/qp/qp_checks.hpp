#pragma once
// Checks shared by the focused QP tests: a returned solution against the solver's contract,
// the scaled KKT residuals and the enumeration reference (qp_reference.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "planner/qp/dense_qp.hpp"
#include "qp_instances.hpp"
#include "qp_reference.hpp"

namespace fleet::test::qp_checks {

namespace ref = fleet::test::qp_reference;
using namespace fleet::test::qp_instances;
using fleet::planner::qp::DenseQp;
using fleet::planner::qp::QpProblem;
using fleet::planner::qp::QpSolution;
using fleet::planner::qp::QpStatus;
using fleet::planner::qp::qp_status_name;

constexpr double kKktTol = 1e-5;  ///< every scaled KKT residual
constexpr double kUTol = 1e-4;    ///< |u - u_ref|_inf / (1 + |u_ref|_inf), see u_tolerance
constexpr double kObjTol = 1e-5;  ///< |J - J_ref| / objective_scale(u_ref)
/// check_optimal compares with the enumeration only up to this many active sets (KKT always).
constexpr std::uint64_t kMaxEnumeration = 20000;

inline double max_abs(const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m = std::max(m, std::fabs(x));
    return m;
}

/// Scaled u tolerance: kUTol, or when larger 1e-6 cond(H) (about 8 cond(H) float epsilons:
/// the forward error float arithmetic can promise on an ill-conditioned H) or kKktTol times
/// the condition number of the active rows (how far the primal tolerance may move u along
/// nearly parallel active rows). The KKT residuals, a backward error, are the real measure.
inline double u_tolerance(double cond_h, double cond_rows) {
    return std::max(std::max(kUTol, 1e-6 * cond_h), kKktTol * cond_rows);
}

inline double cond_of(const ref::Problem& rp) {
    double lo = 0.0, hi = 0.0;
    ref::symmetric_eigen_range(rp.H, rp.n, lo, hi);
    return hi / lo;
}

template <int N, int M>
bool u_finite(const QpSolution<N, M>& s) {
    for (int j = 0; j < N; ++j)
        if (!std::isfinite(s.u(j))) return false;
    return true;
}

/// The contract of any returned solution: iteration bound, finite u; for Optimal also the
/// active mask, its count and lambda = 0 outside it.
template <int N, int M>
std::string check_contract(const QpProblem<N, M>& p, const QpSolution<N, M>& s) {
    std::string why;
    if (s.iterations > DenseQp<N, M>::kMaxIterations) {
        why += format("\n  iterations %u > kMaxIterations %d", static_cast<unsigned>(s.iterations),
                      DenseQp<N, M>::kMaxIterations);
    }
    if (!u_finite(s)) why += "\n  u not finite";
    if (s.status != QpStatus::Optimal) return why;
    const int rows = std::max(0, std::min(p.rows, M));
    const std::uint32_t in_use = rows >= 32 ? 0xffffffffu : ((1u << rows) - 1u);
    if ((s.active_mask & ~in_use) != 0) why += format("\n  active_mask 0x%x beyond rows=%d", s.active_mask, rows);
    if (s.active_count != __builtin_popcount(s.active_mask)) {
        why += format("\n  active_count %u != popcount(0x%x)", static_cast<unsigned>(s.active_count), s.active_mask);
    }
    for (int i = 0; i < M; ++i) {
        const float l = s.lambda(i);
        if (!std::isfinite(l) || (((s.active_mask >> i) & 1u) == 0 && l != 0.0f)) {
            why += format("\n  lambda[%d] = %.9g, row %s the active set", i, static_cast<double>(l),
                          ((s.active_mask >> i) & 1u) ? "in" : "not in");
        }
    }
    return why;
}

/// Optimal, contract, scaled KKT <= kKktTol, and u / objective against the enumeration
/// (when it has at most kMaxEnumeration subsets to try).
/// "" when all hold; otherwise what failed, the problem and the solution.
template <int N, int M>
std::string check_optimal(const QpProblem<N, M>& p, const QpSolution<N, M>& s) {
    const ref::Problem rp = to_reference(p);
    std::string why = check_contract(p, s);
    if (s.status != QpStatus::Optimal) {
        why += format("\n  expected optimal, got %s", qp_status_name(s.status));
    } else {
        const std::vector<double> u = u_of(s);
        const std::vector<double> l = lambda_of(s, rp.m);
        const ref::Residuals r = ref::kkt_residuals(rp, u.data(), l.data());
        if (!(r.max() <= kKktTol)) {
            why += format("\n  scaled KKT residuals stationarity %.3g primal %.3g dual %.3g complementarity %.3g",
                          r.stationarity, r.primal, r.dual, r.complementarity);
        }
        if (ref::subsets_up_to(rp.m, rp.n) > kMaxEnumeration) {
            if (!why.empty()) why += "\n  problem " + ref::describe(rp) + "\n  got " + describe_solution(s);
            return why;
        }
        const ref::Solution e = ref::solve_by_enumeration(rp);
        if (e.status != ref::Status::Optimal) {
            why += "\n  the reference finds no optimum (test data error)";
        } else {
            double du = 0.0;
            for (int j = 0; j < N; ++j) du = std::max(du, std::fabs(u[static_cast<std::size_t>(j)] - e.u[static_cast<std::size_t>(j)]));
            const double eu = du / (1.0 + max_abs(e.u));
            const double tol_u = u_tolerance(cond_of(rp), e.basis_cond);
            const double eJ = std::fabs(ref::objective(rp, u.data()) - e.objective) / ref::objective_scale(rp, e.u.data());
            if (!(eu <= tol_u)) why += format("\n  u differs from the enumeration by %.3g scaled (> %.3g)", eu, tol_u);
            if (!(eJ <= kObjTol)) why += format("\n  objective differs from the enumeration by %.3g scaled", eJ);
            if (!why.empty()) {
                why += "\n  reference u=" + ref::describe_vector(e.u.data(), N) +
                       " lambda=" + ref::describe_vector(e.lambda.data(), rp.m) + format(" J=%.12g", e.objective);
            }
        }
    }
    if (!why.empty()) why += "\n  problem " + ref::describe(rp) + "\n  got " + describe_solution(s);
    return why;
}

/// Scaled distance |u - v|_inf / (1 + |v|_inf).
template <int N, int M>
double scaled_distance(const QpSolution<N, M>& s, const std::vector<double>& v) {
    double d = 0.0;
    for (int j = 0; j < N; ++j) d = std::max(d, std::fabs(static_cast<double>(s.u(j)) - v[static_cast<std::size_t>(j)]));
    return d / (1.0 + max_abs(v));
}

}  // namespace fleet::test::qp_checks
