// Property test of the dense QP solver (firmware/planner/qp/dense_qp.hpp) on seeded random
// strictly convex QPs (qp_instances.hpp) against the double reference (qp_reference.hpp).
//
// 10 500 instances: <1,4> 1000, <2,10> 2500, <3,8> 2500, <3,20> 2500, <4,20> 2000; rows
// vary per instance (0..M). Each instance is solved twice: cold (a fresh solver,
// warm_start = false) and warm (one solver per size that keeps its active set from the
// previous, unrelated instance, which stresses the warm-start repair). Checked:
//  - contract: iterations <= kMaxIterations, u finite; Optimal: active_mask only on rows in
//    use, active_count = popcount(active_mask), lambda = 0 outside the mask, lambda finite;
//  - the reference's verdict agrees with the construction (infeasible exactly when built so);
//  - feasible: status Optimal, scaled KKT residuals (qp_reference.hpp) <= kKktTol (qp_checks.hpp);
//    where the reference enumerated (n <= 3 always, n = 4 when rows <= 12):
//    |u - u_ref|_inf / (1 + |u_ref|_inf) <= u_tolerance = max(kUTol, 1e-6 cond(H),
//    kKktTol cond(active rows)) and
//    |J(u) - J(u_ref)| / objective_scale(u_ref) <= kObjTol;
//  - infeasible: status Infeasible.
// A failure report names the seed, sizes, kind and condition number, prints the instance
// (%.9g: the floats exactly), the residuals, the unscaled stationarity vector, every
// violated or multiplier-carrying row, and the reference's u, lambda and objective; the
// summary counts the failed solves by kind.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "planner/qp/dense_qp.hpp"
#include "qp_checks.hpp"
#include "tested_qp.hpp"
#include "qp_instances.hpp"
#include "qp_reference.hpp"

// CppUTest last: its new/malloc macros must not reach the standard headers.
#include "CppUTest/TestHarness.h"

namespace {

namespace ref = fleet::test::qp_reference;
using namespace fleet::test::qp_instances;
using namespace fleet::test::qp_checks;
using fleet::planner::qp::DenseQp;
using fleet::planner::qp::QpSolution;
using fleet::planner::qp::QpStatus;
using fleet::planner::qp::qp_status_name;

constexpr int kEnumerateRowsN4 = 12;  // n = 4: enumerate only up to this many rows
constexpr int kReported = 5;

/// The unscaled stationarity vector, the rows that are violated or carry a multiplier, and
/// |u_unc| (the unconstrained minimiser), for a failure report.
std::string residual_details(const ref::Problem& rp, const std::vector<double>& u, const std::vector<double>& lambda) {
    std::vector<double> res(static_cast<std::size_t>(rp.n));
    for (int j = 0; j < rp.n; ++j) {
        double v = rp.f[static_cast<std::size_t>(j)];
        for (int k = 0; k < rp.n; ++k) v += rp.h(j, k) * u[static_cast<std::size_t>(k)];
        for (int i = 0; i < rp.m; ++i) v -= rp.a(i, j) * lambda[static_cast<std::size_t>(i)];
        res[static_cast<std::size_t>(j)] = v;
    }
    std::string s = "Hu + f - A'lambda = " + ref::describe_vector(res.data(), rp.n) + "; rows (slack, lambda):";
    for (int i = 0; i < rp.m; ++i) {
        double ax = 0.0;
        for (int j = 0; j < rp.n; ++j) ax += rp.a(i, j) * u[static_cast<std::size_t>(j)];
        const double slack = ax - rp.b[static_cast<std::size_t>(i)];
        if (slack < 0.0 || lambda[static_cast<std::size_t>(i)] != 0.0) {
            s += format(" %d:(%.3g, %.9g)", i, slack, lambda[static_cast<std::size_t>(i)]);
        }
    }
    const std::vector<double> uu = ref::unconstrained_minimiser(rp);
    return s + format("; |u_unconstrained|_inf = %.3g", max_abs(uu));
}

struct Worst {
    double kkt = 0.0, u = 0.0, obj = 0.0;
    std::uint32_t kkt_seed = 0, u_seed = 0, obj_seed = 0;
    long solves = 0, optimal = 0, infeasible = 0, compared = 0;
    long iterations_cold = 0, iterations_warm = 0;
    // failed solves by kind
    long wrong_status = 0, contract = 0, stationarity = 0, primal = 0, dual = 0, complementarity = 0, u_off = 0,
         objective_off = 0;
    std::string text() const {
        return format("%ld solves (%ld optimal, %ld infeasible, %ld compared with the enumeration); worst scaled KKT "
                      "%.3g (seed %u), worst u error %.3g (seed %u), worst objective error %.3g (seed %u); failed "
                      "solves: status %ld, contract %ld, stationarity %ld, primal %ld, dual %ld, complementarity %ld, "
                      "u %ld, objective %ld; iterations cold %ld, warm %ld",
                      solves, optimal, infeasible, compared, kkt, kkt_seed, u, u_seed, obj, obj_seed, wrong_status,
                      contract, stationarity, primal, dual, complementarity, u_off, objective_off, iterations_cold,
                      iterations_warm);
    }
};

/// Everything wrong with one returned solution, "" when nothing is.
template <int N, int M>
std::string check_solution(const Instance<N, M>& inst, const ref::Problem& rp, const ref::Solution* expected,
                           bool feasible, const QpSolution<N, M>& got, const char* mode, Worst& worst) {
    std::string why;
    const int rows = rp.m;
    ++worst.solves;
    if (got.iterations > DenseQp<N, M>::kMaxIterations) {
        why += format("\n  %s: iterations %u > kMaxIterations %d", mode, static_cast<unsigned>(got.iterations),
                      DenseQp<N, M>::kMaxIterations);
    }
    const std::vector<double> u = u_of(got);
    for (double v : u) {
        if (!std::isfinite(v)) {
            why += format("\n  %s: u not finite", mode);
            break;
        }
    }
    if (!feasible) {
        if (got.status != QpStatus::Infeasible) {
            ++worst.wrong_status;
            why += format("\n  %s: expected infeasible, got %s", mode, qp_status_name(got.status));
        } else {
            ++worst.infeasible;
        }
        return why.empty() ? why : why + "\n  " + mode + ": " + describe_solution(got);
    }
    if (got.status != QpStatus::Optimal) {
        ++worst.wrong_status;
        why += format("\n  %s: expected optimal, got %s", mode, qp_status_name(got.status));
        if (expected != nullptr) why += "\n  reference u=" + ref::describe_vector(expected->u.data(), N);
        return why + "\n  " + mode + ": " + describe_solution(got);
    }
    ++worst.optimal;
    // contract of an Optimal solution
    const std::uint32_t in_use = rows >= 32 ? 0xffffffffu : ((1u << rows) - 1u);
    if ((got.active_mask & ~in_use) != 0) {
        why += format("\n  %s: active_mask 0x%x names rows beyond rows=%d", mode, got.active_mask, rows);
    }
    if (got.active_count != __builtin_popcount(got.active_mask)) {
        why += format("\n  %s: active_count %u != popcount(active_mask 0x%x)", mode,
                      static_cast<unsigned>(got.active_count), got.active_mask);
    }
    for (int i = 0; i < M; ++i) {
        const float l = got.lambda(i);
        if (!std::isfinite(l) || (((got.active_mask >> i) & 1u) == 0 && l != 0.0f)) {
            why += format("\n  %s: lambda[%d] = %.9g with row %s the active set", mode, i, static_cast<double>(l),
                          ((got.active_mask >> i) & 1u) ? "in" : "not in");
            break;
        }
    }
    if (!why.empty()) ++worst.contract;
    // KKT
    const std::vector<double> lambda = lambda_of(got, rows);
    const ref::Residuals r = ref::kkt_residuals(rp, u.data(), lambda.data());
    if (r.max() > worst.kkt) {
        worst.kkt = r.max();
        worst.kkt_seed = inst.seed;
    }
    if (!(r.max() <= kKktTol)) {
        worst.stationarity += r.stationarity > kKktTol ? 1 : 0;
        worst.primal += r.primal > kKktTol ? 1 : 0;
        worst.dual += r.dual > kKktTol ? 1 : 0;
        worst.complementarity += r.complementarity > kKktTol ? 1 : 0;
        why += format("\n  %s: scaled KKT residuals stationarity %.3g primal %.3g dual %.3g complementarity %.3g > %.0e",
                      mode, r.stationarity, r.primal, r.dual, r.complementarity, kKktTol);
        why += "\n    " + residual_details(rp, u, lambda);
    }
    // the enumeration
    if (expected != nullptr) {
        ++worst.compared;
        double du = 0.0;
        for (int j = 0; j < N; ++j) du = std::max(du, std::fabs(u[static_cast<std::size_t>(j)] - expected->u[static_cast<std::size_t>(j)]));
        const double eu = du / (1.0 + max_abs(expected->u));
        const double J = ref::objective(rp, u.data());
        const double eJ = std::fabs(J - expected->objective) / ref::objective_scale(rp, expected->u.data());
        if (eu > worst.u) {
            worst.u = eu;
            worst.u_seed = inst.seed;
        }
        if (eJ > worst.obj) {
            worst.obj = eJ;
            worst.obj_seed = inst.seed;
        }
        const double tol_u = u_tolerance(inst.cond, expected->basis_cond);
        if (!(eu <= tol_u)) {
            ++worst.u_off;
            why += format("\n  %s: u differs from the enumeration by %.3g scaled (> %.3g)", mode, eu, tol_u);
        }
        if (!(eJ <= kObjTol)) {
            ++worst.objective_off;
            why += format("\n  %s: objective %.12g, enumeration %.12g: %.3g scaled (> %.0e)", mode, J,
                          expected->objective, eJ, kObjTol);
        }
        if (!why.empty()) {
            why += "\n  reference u=" + ref::describe_vector(expected->u.data(), N) +
                   " lambda=" + ref::describe_vector(expected->lambda.data(), rows) +
                   format(" J=%.12g active set 0x%x (condition %.3g)", expected->objective, expected->active_set,
                          expected->basis_cond);
        }
    }
    return why.empty() ? why : why + "\n  " + mode + ": " + describe_solution(got);
}

template <int N, int M>
void run_property(std::uint32_t first_seed, int count) {
    int failed = 0;
    std::string report;
    Worst worst;
    fleet::test::TestedQp<N, M> warm_solver;
    QpSolution<N, M> cold_out, warm_out;
    for (int k = 0; k < count; ++k) {
        const std::uint32_t seed = first_seed + static_cast<std::uint32_t>(k);
        const Instance<N, M> inst = make_instance<N, M>(seed);
        const ref::Problem rp = to_reference(inst.p);
        const bool enumerate = N <= 3 || rp.m <= kEnumerateRowsN4;
        ref::Solution expected;
        std::string why;
        bool feasible = inst.kind != Kind::Infeasible;
        if (enumerate) {
            expected = ref::solve_by_enumeration(rp);
            const bool ref_feasible = expected.status == ref::Status::Optimal;
            if (ref_feasible != feasible) {
                why += format("\n  reference says %s, the instance was built %s",
                              ref_feasible ? "feasible" : "infeasible", kind_name(inst.kind));
            }
        }
        fleet::test::TestedQp<N, M> cold_solver;
        cold_solver.solve(inst.p, cold_out, false);
        warm_solver.solve(inst.p, warm_out, true);
        worst.iterations_cold += cold_out.iterations;
        worst.iterations_warm += warm_out.iterations;
        const ref::Solution* exp = enumerate && feasible ? &expected : nullptr;
        why += check_solution(inst, rp, exp, feasible, cold_out, "cold", worst);
        why += check_solution(inst, rp, exp, feasible, warm_out, "warm", worst);
        if (!why.empty()) {
            if (failed < kReported) report += format("\n[%d] ", failed + 1) + inst.describe() + why;
            ++failed;
        }
    }
    const std::string label = format("<%d,%d> seeds %u..%u: %d of %d instances failed; ", N, M, first_seed,
                                     first_seed + static_cast<std::uint32_t>(count) - 1, failed, count) +
                              worst.text() + format(" (first %d failures below)", kReported);
    CHECK_TEXT(failed == 0, (label + report).c_str());
}

}  // namespace

TEST_GROUP(QpRandom){};

TEST(QpRandom, N1M4) { run_property<1, 4>(1000000u, 1000); }
TEST(QpRandom, N2M10) { run_property<2, 10>(2000000u, 2500); }
TEST(QpRandom, N3M8) { run_property<3, 8>(3000000u, 2500); }
TEST(QpRandom, N3M20) { run_property<3, 20>(4000000u, 2500); }
TEST(QpRandom, N4M20) { run_property<4, 20>(5000000u, 2000); }
