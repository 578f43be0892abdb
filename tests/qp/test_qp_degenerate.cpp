// Focused cases of the dense QP solver: dependent and degenerate constraints, zero rows,
// trivial problems, infeasible hard rows, invalid input, warm start, allocations.
// Every Optimal result is also checked against the scaled KKT residuals and the
// enumeration reference (qp_checks.hpp).
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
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

/// Appends the row a'u >= b.
template <int N, int M>
void add_row(QpProblem<N, M>& p, std::initializer_list<float> a, float b) {
    int j = 0;
    for (float v : a) p.A(p.rows, j++) = v;
    p.b(p.rows) = b;
    ++p.rows;
}

template <int N, int M>
QpProblem<N, M> empty_problem(std::initializer_list<float> h_diag, std::initializer_list<float> f) {
    QpProblem<N, M> p;
    p.rows = 0;
    int j = 0;
    for (float v : h_diag) {
        p.H(j, j) = v;
        ++j;
    }
    j = 0;
    for (float v : f) p.f(j++) = v;
    return p;
}

template <int N, int M>
std::string u_is(const QpSolution<N, M>& s, std::initializer_list<double> expected, double tol) {
    const std::vector<double> v(expected);
    const double d = scaled_distance(s, v);
    if (d <= tol) return "";
    return "\n  u differs from " + ref::describe_vector(v.data(), N) + format(" by %.3g scaled", d);
}

template <int N, int M>
QpSolution<N, M> solve_cold(const QpProblem<N, M>& p) {
    fleet::test::TestedQp<N, M> solver;
    QpSolution<N, M> s;
    solver.solve(p, s, false);
    return s;
}

/// Both a fresh solver and warm_start = false after an unrelated solve must give Optimal and pass check_optimal.
template <int N, int M>
std::string check_optimal_both(const QpProblem<N, M>& p, QpSolution<N, M>& out) {
    out = solve_cold(p);
    std::string why = check_optimal(p, out);
    fleet::test::TestedQp<N, M> solver;
    QpProblem<N, M> other = p;
    for (int j = 0; j < N; ++j) other.f(j) = 5.0f * static_cast<float>(j + 1);
    QpSolution<N, M> tmp;
    solver.solve(other, tmp, true);
    solver.solve(p, tmp, true);  // warm from the other problem's active set
    const std::string warm = check_optimal(p, tmp);
    if (!warm.empty()) why += "\n  (warm start)" + warm;
    return why;
}

/// check_optimal_both, then u against a known optimum (in that order: s is filled first).
template <int N, int M>
std::string check_optimal_at(const QpProblem<N, M>& p, QpSolution<N, M>& s, std::initializer_list<double> expected,
                             double tol) {
    std::string why = check_optimal_both(p, s);
    why += u_is(s, expected, tol);
    return why;
}

}  // namespace

// ---------------------------------------------------------------------------------------

TEST_GROUP(QpDegenerate){};

TEST(QpDegenerate, DuplicatedRows) {
    // H = I, f = 0; x >= 1 twice, y >= 1 three times: u = (1, 1); the multipliers of each
    // group sum to 1 (Hu + f = A'lambda), split any way between the copies.
    QpProblem<2, 6> p = empty_problem<2, 6>({1, 1}, {0, 0});
    add_row(p, {1, 0}, 1);
    add_row(p, {0, 1}, 1);
    add_row(p, {1, 0}, 1);
    add_row(p, {0, 1}, 1);
    add_row(p, {0, 1}, 1);
    QpSolution<2, 6> s;
    std::string why = check_optimal_at(p, s, {1.0, 1.0}, 1e-6);
    const double lx = static_cast<double>(s.lambda(0) + s.lambda(2));
    const double ly = static_cast<double>(s.lambda(1) + s.lambda(3) + s.lambda(4));
    if (std::fabs(lx - 1.0) > 1e-5 || std::fabs(ly - 1.0) > 1e-5) why += format("\n  multiplier sums %.9g, %.9g", lx, ly);
    CHECK_TEXT(why.empty(), why.c_str());

    // the same in 3-D with a coupled H and every row duplicated
    QpProblem<3, 8> q;
    q.H << 4, 1, 0.5f, 1, 3, -0.25f, 0.5f, -0.25f, 2;
    q.f << -1, 2, 3;
    q.rows = 0;
    add_row(q, {1, 1, 1}, 1);
    add_row(q, {0, 1, -1}, 0.5f);
    add_row(q, {1, 1, 1}, 1);
    add_row(q, {0, 1, -1}, 0.5f);
    add_row(q, {-1, 0, 0}, -3);
    add_row(q, {-1, 0, 0}, -3);
    QpSolution<3, 8> t;
    why = check_optimal_both(q, t);
    CHECK_TEXT(t.active_count >= 1, describe_solution(t).c_str());
    CHECK_TEXT(why.empty(), why.c_str());
}

TEST(QpDegenerate, ScaledDuplicateRows) {
    // a = (1, 2), a'u >= 3 as 1x, 2x, 0.5x and 4x copies; H = I, f = 0:
    // u = 3 a / |a|^2 = (0.6, 1.2) and sum_i s_i lambda_i = 3/5.
    QpProblem<2, 4> p = empty_problem<2, 4>({1, 1}, {0, 0});
    add_row(p, {1, 2}, 3);
    add_row(p, {2, 4}, 6);
    add_row(p, {0.5f, 1}, 1.5f);
    add_row(p, {4, 8}, 12);
    QpSolution<2, 4> s;
    std::string why = check_optimal_at(p, s, {0.6, 1.2}, 1e-6);
    const double total = static_cast<double>(s.lambda(0) + 2 * s.lambda(1) + 0.5f * s.lambda(2) + 4 * s.lambda(3));
    if (std::fabs(total - 0.6) > 1e-5) why += format("\n  sum s_i lambda_i = %.9g, expected 0.6", total);
    CHECK_TEXT(why.empty(), why.c_str());

    // opposite scaled copies make an equality: a'u >= 3 and -2a'u >= -6 (a'u = 3), with the
    // unconstrained optimum on either side of the line
    for (float side : {-4.0f, 4.0f}) {
        QpProblem<2, 4> q = empty_problem<2, 4>({2, 1}, {side, -side});
        add_row(q, {1, 2}, 3);
        add_row(q, {-2, -4}, -6);
        QpSolution<2, 4> t;
        const std::string w = check_optimal_both(q, t);
        const double on_line = static_cast<double>(t.u(0) + 2 * t.u(1));
        CHECK_TEXT(w.empty(), w.c_str());
        CHECK_TEXT(std::fabs(on_line - 3.0) < 1e-5, format("a'u = %.9g, expected 3 (f side %g)", on_line,
                                                           static_cast<double>(side)).c_str());
    }
}

TEST(QpDegenerate, ZeroRowsWithNonPositiveBAreIgnored) {
    // 0'u >= 0, 0'u >= -1, 0'u >= -0 among real rows: the solution is that of the real rows
    QpProblem<2, 6> p = empty_problem<2, 6>({2, 1}, {-4, 2});
    add_row(p, {0, 0}, 0);
    add_row(p, {-1, 0}, -1);  // x <= 1
    add_row(p, {0, 0}, -1);
    add_row(p, {0, 1}, 0);    // y >= 0
    add_row(p, {0, 0}, -0.0f);
    QpSolution<2, 6> s;
    // unconstrained (2, -2) -> (1, 0)
    const std::string why = check_optimal_at(p, s, {1.0, 0.0}, 1e-6);
    CHECK_TEXT(why.empty(), why.c_str());

    // only zero rows: the unconstrained optimum, nothing active with a multiplier
    QpProblem<2, 6> q = empty_problem<2, 6>({2, 1}, {-4, 2});
    add_row(q, {0, 0}, 0);
    add_row(q, {0, 0}, -3);
    QpSolution<2, 6> t;
    const std::string w = check_optimal_at(q, t, {2.0, -2.0}, 1e-6);
    CHECK_TEXT(w.empty(), w.c_str());
}

TEST(QpDegenerate, ZeroRowWithPositiveBIsInfeasible) {
    for (float b : {1.0f, 1e-3f, 1e6f}) {
        QpProblem<2, 4> p = empty_problem<2, 4>({1, 1}, {1, -1});
        add_row(p, {1, 0}, -1);
        add_row(p, {0, 0}, b);
        add_row(p, {0, 1}, -1);
        for (bool warm : {false, true}) {
            fleet::test::TestedQp<2, 4> solver;
            QpSolution<2, 4> s;
            solver.solve(p, s, warm);
            const std::string why = check_contract(p, s);
            CHECK_TEXT(s.status == QpStatus::Infeasible && why.empty(),
                       (format("0'u >= %g: ", static_cast<double>(b)) + describe_solution(s) + why).c_str());
        }
        CHECK(ref::solve_by_enumeration(to_reference(p)).status == ref::Status::Infeasible);
    }
}

TEST(QpDegenerate, UnconstrainedOptimumAlreadyFeasible) {
    // H = [[3, 1], [1, 2]], f = (-1, -1): u = H^-1 (1, 1) = (0.2, 0.4), all rows slack
    QpProblem<2, 5> p;
    p.H << 3, 1, 1, 2;
    p.f << -1, -1;
    p.rows = 0;
    add_row(p, {1, 0}, -1);
    add_row(p, {0, 1}, -1);
    add_row(p, {-1, -1}, -2);
    add_row(p, {1, -1}, -5);
    fleet::test::TestedQp<2, 5> fresh;
    QpSolution<2, 5> s;
    fresh.solve(p, s);  // default: warm start, but nothing to warm from
    std::string why = check_optimal(p, s) + u_is(s, {0.2, 0.4}, 1e-6);
    CHECK_TEXT(why.empty(), why.c_str());
    CHECK_TEXT(s.iterations == 0 && s.active_count == 0 && s.active_mask == 0, describe_solution(s).c_str());
    for (int i = 0; i < 5; ++i) CHECK(s.lambda(i) == 0.0f);

    // cold after a solve with constraints active: still no iteration
    QpProblem<2, 5> q = p;
    q.f << 10, 10;
    QpSolution<2, 5> t;
    fresh.solve(q, t);
    CHECK_TEXT(t.status == QpStatus::Optimal && t.active_count > 0, describe_solution(t).c_str());
    fresh.solve(p, s, false);
    CHECK_TEXT(s.iterations == 0 && s.active_count == 0 && s.status == QpStatus::Optimal, describe_solution(s).c_str());
    // reset() forgets the warm set: same as cold
    fresh.solve(q, t);
    fresh.reset();
    fresh.solve(p, s, true);
    CHECK_TEXT(s.iterations == 0 && s.active_count == 0 && s.status == QpStatus::Optimal, describe_solution(s).c_str());
}

TEST(QpDegenerate, NoRows) {
    // rows = 0 with garbage in A and b (ignored): u = -H^-1 f = (1, -2, 0.5)
    QpProblem<3, 4> p;
    p.H << 2, 0, 0, 0, 1, 0, 0, 0, 4;
    p.f << -2, 2, -2;
    p.A.setConstant(7.0f);
    p.b.setConstant(1e3f);
    p.rows = 0;
    QpSolution<3, 4> s;
    const std::string why = check_optimal_at(p, s, {1.0, -2.0, 0.5}, 1e-6);
    CHECK_TEXT(why.empty(), why.c_str());
    CHECK_TEXT(s.iterations == 0 && s.active_count == 0, describe_solution(s).c_str());

    // M = 0
    QpProblem<2, 0> q;
    q.H << 1, 0.5f, 0.5f, 1;
    q.f << -1.5f, -1.5f;  // u = (1, 1)
    QpSolution<2, 0> t;
    const std::string w = check_optimal_at(q, t, {1.0, 1.0}, 1e-6);
    CHECK_TEXT(w.empty(), w.c_str());
}

TEST(QpDegenerate, MoreActiveConstraintsThanVariables2D) {
    // x >= 1, y >= 1, x + y >= 2, x + 2y >= 3, 2x + y >= 3 all pass through (1, 1); the
    // unconstrained optimum lies in the cone where all of them are needed or implied
    for (int variant = 0; variant < 4; ++variant) {
        const float fx = variant == 0 ? 0.0f : variant == 1 ? 1.0f : variant == 2 ? 3.0f : -0.5f;
        const float fy = variant == 0 ? 0.0f : variant == 1 ? 3.0f : variant == 2 ? 1.0f : 0.5f;
        QpProblem<2, 8> p = empty_problem<2, 8>({1, 1}, {fx, fy});
        add_row(p, {1, 2}, 3);
        add_row(p, {1, 0}, 1);
        add_row(p, {1, 1}, 2);
        add_row(p, {0, 1}, 1);
        add_row(p, {2, 1}, 3);
        add_row(p, {3, 3}, 6);  // scaled copy too
        QpSolution<2, 8> s;
        const std::string why = check_optimal_at(p, s, {1.0, 1.0}, 1e-6);
        CHECK_TEXT(why.empty(), (format("variant %d", variant) + why).c_str());
    }
}

TEST(QpDegenerate, MoreActiveConstraintsThanVariables3D) {
    // six planes through (1, -1, 2) with normals in the open half-space of d0 = (1, 1, 1)
    QpProblem<3, 8> p;
    p.H << 2, 0.5f, 0, 0.5f, 1, 0.25f, 0, 0.25f, 3;
    p.rows = 0;
    const float v[3] = {1, -1, 2};
    const float rows[6][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {2, 1, 1}, {1, 2, 3}};
    for (const auto& a : rows) add_row(p, {a[0], a[1], a[2]}, a[0] * v[0] + a[1] * v[1] + a[2] * v[2]);
    // f = -H v + sum mu_i a_i with mu > 0 on every row: v optimal, all six active
    for (int j = 0; j < 3; ++j) {
        float fj = 0.0f;
        for (int k = 0; k < 3; ++k) fj -= p.H(j, k) * v[k];
        for (const auto& a : rows) fj += 0.5f * a[j];
        p.f(j) = fj;
    }
    QpSolution<3, 8> s;
    const std::string why = check_optimal_at(p, s, {1.0, -1.0, 2.0}, 1e-6);
    CHECK_TEXT(why.empty(), why.c_str());
}

TEST(QpDegenerate, RandomDegenerateVerticesExact) {
    // 300 vertices v (integers) with k = n+1 .. n+4 rows through them (small integer normals
    // turned into the half-space of d0), H integer diagonal-dominant, f = -H v + sum mu_i a_i
    // with dyadic mu_i >= 0: all exact in float, v the unique optimum.
    std::string report;
    int failed = 0;
    for (std::uint32_t seed = 7000; seed < 7300; ++seed) {
        std::mt19937 rng(seed);
        QpProblem<3, 8> p;
        const int n = 3;
        p.rows = 0;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) p.H(i, j) = i == j ? static_cast<float>(uniform_int(rng, 4, 9)) : 0.0f;
        p.H(0, 1) = p.H(1, 0) = static_cast<float>(uniform_int(rng, -2, 2));
        p.H(1, 2) = p.H(2, 1) = static_cast<float>(uniform_int(rng, -1, 1));
        float v[3], d0[3];
        for (int j = 0; j < n; ++j) {
            v[j] = static_cast<float>(uniform_int(rng, -3, 3));
            d0[j] = static_cast<float>(uniform_int(rng, 1, 3)) * (chance(rng, 0.5) ? 1.0f : -1.0f);
        }
        const int k = uniform_int(rng, n + 1, n + 4);
        float f[3] = {0, 0, 0};
        for (int j = 0; j < n; ++j)
            for (int c = 0; c < n; ++c) f[j] -= p.H(j, c) * v[c];
        while (p.rows < k) {
            float a[3];
            float ad = 0.0f, b = 0.0f;
            for (int j = 0; j < n; ++j) {
                a[j] = static_cast<float>(uniform_int(rng, -3, 3));
                ad += a[j] * d0[j];
            }
            if (ad == 0.0f) continue;
            if (ad < 0.0f)
                for (float& x : a) x = -x;
            for (int j = 0; j < n; ++j) b += a[j] * v[j];
            add_row(p, {a[0], a[1], a[2]}, b);
            const float mu = static_cast<float>(uniform_int(rng, 0, 8)) * 0.25f;
            for (int j = 0; j < n; ++j) f[j] += mu * a[j];
        }
        for (int j = 0; j < n; ++j) p.f(j) = f[j];
        QpSolution<3, 8> s;
        const std::string why = check_optimal_at(p, s, {v[0], v[1], v[2]}, 1e-5);
        if (!why.empty()) {
            if (failed < 5) report += format("\n[seed %u]", seed) + why;
            ++failed;
        }
    }
    CHECK_TEXT(failed == 0, (format("%d of 300 degenerate vertices failed", failed) + report).c_str());
}

TEST(QpDegenerate, InfeasibleHardRowsAreReported) {
    struct Case {
        const char* name;
        std::vector<std::vector<float>> rows;  // a..., b
    };
    const std::vector<Case> cases = {
        {"x >= 1, -x >= 0", {{1, 0, 0, 1}, {-1, 0, 0, 0}}},
        {"x >= 1, -x >= -0.999 (narrow gap)", {{1, 0, 0, 1}, {-1, 0, 0, -0.999f}}},
        {"empty triangle x >= 1, y >= 1, x + y <= 1", {{1, 0, 0, 1}, {0, 1, 0, 1}, {-1, -1, 0, -1}}},
        {"empty simplex x, y, z >= 1, x + y + z <= 2", {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {-1, -1, -1, -2}}},
        {"box |u| <= 1 and a cut x + y + z >= 4",
         {{1, 0, 0, -1}, {-1, 0, 0, -1}, {0, 1, 0, -1}, {0, -1, 0, -1}, {0, 0, 1, -1}, {0, 0, -1, -1}, {1, 1, 1, 4}}},
        {"parallel scaled rows with a gap: 2x + 2y >= 4, -x - y >= -1.5", {{2, 2, 0, 4}, {-1, -1, 0, -1.5f}}},
        {"many feasible rows then a contradiction",
         {{1, 0, 0, -5}, {0, 1, 0, -5}, {0, 0, 1, -5}, {1, 1, 0, -5}, {0, 1, 1, -5}, {1, 0, 1, -5}, {0, 0, 1, 3},
          {0, 0, -1, -2}}},
    };
    for (const Case& c : cases) {
        QpProblem<3, 8> p;
        p.H << 2, 0.5f, 0, 0.5f, 1, 0, 0, 0, 1;
        p.f << -1, 0.5f, 2;
        p.rows = 0;
        for (const auto& r : c.rows) add_row(p, {r[0], r[1], r[2]}, r[3]);
        CHECK_TEXT(ref::solve_by_enumeration(to_reference(p)).status == ref::Status::Infeasible, c.name);
        fleet::test::TestedQp<3, 8> solver;
        for (int pass = 0; pass < 3; ++pass) {  // cold, then warm from its own (infeasible) result twice
            QpSolution<3, 8> s;
            solver.solve(p, s, pass > 0);
            const std::string why = check_contract(p, s);
            CHECK_TEXT(s.status == QpStatus::Infeasible && why.empty(),
                       (format("%s, pass %d: ", c.name, pass) + describe_solution(s) + why).c_str());
        }
        // a feasible problem afterwards, warm: not poisoned by the infeasible one
        QpProblem<3, 8> q = p;
        q.rows = 1;
        QpSolution<3, 8> t;
        solver.solve(q, t, true);
        const std::string why = check_optimal(q, t);
        CHECK_TEXT(why.empty(), (format("%s, then its first row alone: ", c.name) + why).c_str());
    }
}

TEST(QpDegenerate, HighestRowIndexAndFullMask) {
    // N = 8, M = 32: rows 0..23 slack, rows 24..31 (u_j >= 1) active: bit 31 of the mask
    QpProblem<8, 32> p;
    p.f.setConstant(-0.5f);  // unconstrained u = 0.5, pushed up to 1
    for (int i = 0; i < 24; ++i) {
        p.A(i, i % 8) = -1.0f;
        p.b(i) = -3.0f - static_cast<float>(i);  // u_j <= 3 + i
    }
    for (int j = 0; j < 8; ++j) {
        p.A(24 + j, j) = 1.0f;
        p.b(24 + j) = 1.0f;
    }
    p.rows = 32;
    QpSolution<8, 32> s;
    const std::string why = check_optimal_both(p, s);
    CHECK_TEXT(why.empty(), why.c_str());
    CHECK_TEXT(s.active_mask == 0xff000000u && s.active_count == 8, describe_solution(s).c_str());
    for (int j = 0; j < 8; ++j) DOUBLES_EQUAL(0.5, static_cast<double>(s.lambda(24 + j)), 1e-6);
}

TEST(QpDegenerate, NaNInRowsNotInUseIsIgnored) {
    QpProblem<2, 4> p = empty_problem<2, 4>({1, 1}, {-2, -2});
    add_row(p, {-1, 0}, -1);  // x <= 1
    p.A(2, 0) = std::numeric_limits<float>::quiet_NaN();
    p.b(3) = std::numeric_limits<float>::infinity();
    QpSolution<2, 4> s;
    const std::string why = check_optimal_at(p, s, {1.0, 2.0}, 1e-6);
    CHECK_TEXT(why.empty(), why.c_str());
}

// ---------------------------------------------------------------------------------------

TEST_GROUP(QpInvalidInput){};

namespace {

template <int N, int M>
std::string expect_invalid(const QpProblem<N, M>& p, const char* what) {
    std::string why;
    for (bool warm : {false, true}) {
        fleet::test::TestedQp<N, M> solver;
        QpSolution<N, M> s;
        // give the warm solver a warm set first
        QpProblem<N, M> ok;
        ok.rows = 1;
        ok.A.row(0).setOnes();
        ok.b(0) = 1.0f;
        solver.solve(ok, s, true);
        s.u.setConstant(3.0f);
        const QpStatus st = solver.solve(p, s, warm);
        bool zero = true;
        for (int j = 0; j < N; ++j) zero = zero && s.u(j) == 0.0f;
        if (st != QpStatus::InvalidInput || s.status != QpStatus::InvalidInput || !zero) {
            why += format("\n  %s (%s): returned %s, solution ", what, warm ? "warm" : "cold", qp_status_name(st)) +
                   describe_solution(s);
        }
        // and the solver still works afterwards
        solver.solve(ok, s, true);
        if (s.status != QpStatus::Optimal) why += format("\n  %s: the next valid solve returned %s", what, qp_status_name(s.status));
    }
    return why;
}

}  // namespace

TEST(QpInvalidInput, NonFiniteDataAndNonPositiveDefiniteH) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    auto base = [] {
        QpProblem<2, 4> p;
        p.H << 2, 0.5f, 0.5f, 1;
        p.f << -1, 1;
        p.rows = 2;
        p.A << 1, 0, 0, 1, 0, 0, 0, 0;
        p.b << -1, -1, 0, 0;
        return p;
    };
    std::string why;
    QpProblem<2, 4> p = base();
    p.H(0, 0) = nan;
    why += expect_invalid(p, "NaN in H(0,0)");
    p = base();
    p.H(0, 1) = p.H(1, 0) = nan;
    why += expect_invalid(p, "NaN in H off-diagonal");
    p = base();
    p.H(1, 1) = inf;
    why += expect_invalid(p, "inf in H(1,1)");
    p = base();
    p.f(1) = nan;
    why += expect_invalid(p, "NaN in f");
    p = base();
    p.f(0) = -inf;
    why += expect_invalid(p, "-inf in f");
    p = base();
    p.A(1, 0) = nan;
    why += expect_invalid(p, "NaN in a used row of A");
    p = base();
    p.A(0, 1) = inf;
    why += expect_invalid(p, "inf in a used row of A");
    p = base();
    p.b(0) = nan;
    why += expect_invalid(p, "NaN in b");
    p = base();
    p.b(1) = inf;
    why += expect_invalid(p, "+inf in b");
    p = base();
    p.b(1) = -inf;
    why += expect_invalid(p, "-inf in b");
    p = base();
    p.H << 1, 0, 0, -1;
    why += expect_invalid(p, "H = diag(1, -1)");
    p = base();
    p.H << 1, 0, 0, 0;
    why += expect_invalid(p, "H = diag(1, 0) (singular)");
    p = base();
    p.H << 1, 2, 2, 1;
    why += expect_invalid(p, "H = [[1, 2], [2, 1]] (positive diagonal, indefinite)");
    p = base();
    p.H << -1, 0, 0, -1;
    why += expect_invalid(p, "H = -I");
    p = base();
    p.H.setZero();
    why += expect_invalid(p, "H = 0");
    p = base();
    p.H << 4, 2, 2, 1;
    why += expect_invalid(p, "H = [[4, 2], [2, 1]] (rank 1)");
    QpProblem<3, 4> q;
    q.H << 1, 1, 0, 1, 1, 0, 0, 0, 1;
    q.rows = 0;
    why += expect_invalid(q, "H = [[1, 1, 0], [1, 1, 0], [0, 0, 1]] (singular, positive diagonal)");
    p = base();
    p.rows = 5;
    why += expect_invalid(p, "rows > M");
    p = base();
    p.rows = -1;
    why += expect_invalid(p, "rows < 0");
    CHECK_TEXT(why.empty(), why.c_str());
}

// ---------------------------------------------------------------------------------------

TEST_GROUP(QpWarmStart){};

namespace {

/// A smoothly varying <4,12> problem at step k: fixed H (cond ~ 50), rows whose normals
/// and offsets drift, f moving on a loop; the origin stays strictly feasible.
QpProblem<4, 12> drifting_problem(int k) {
    QpProblem<4, 12> p;
    std::mt19937 rng(4242);  // the fixed part
    const std::vector<double> Hd = random_spd(rng, 4, 50.0, 4.0, 0);
    for (int i = 0; i < 4; ++i)
        for (int j = i; j < 4; ++j) p.H(i, j) = p.H(j, i) = static_cast<float>(Hd[static_cast<std::size_t>(i * 4 + j)]);
    const double t = 0.01 * k;
    p.rows = 12;
    for (int i = 0; i < 12; ++i) {
        double a[4];
        for (double& v : a) v = gaussian(rng);
        const double w = uniform(rng, 0.5, 2.0), ph = uniform(rng, 0.0, 6.3);
        a[i % 4] += 0.8 * std::sin(w * t + ph);
        a[(i + 1) % 4] += 0.8 * std::cos(0.7 * w * t + ph);
        for (int j = 0; j < 4; ++j) p.A(i, j) = static_cast<float>(a[j]);
        p.b(i) = static_cast<float>(-0.5 - 0.4 * (1.0 + std::sin(1.3 * w * t + 2.0 * ph)));
    }
    const double c[4] = {3.0 * std::cos(t), 3.0 * std::sin(1.1 * t), 2.0 * std::cos(0.6 * t + 1.0), 2.5 * std::sin(0.9 * t)};
    for (int i = 0; i < 4; ++i) {
        double fi = 0.0;
        for (int j = 0; j < 4; ++j) fi -= static_cast<double>(p.H(i, j)) * c[j];
        p.f(i) = static_cast<float>(fi);
    }
    return p;
}

template <int N, int M, typename Gen>
void warm_matches_cold(Gen gen, int steps, const char* label) {
    fleet::test::TestedQp<N, M> warm_solver;
    QpSolution<N, M> warm, cold;
    long it_warm = 0, it_cold = 0;
    int failed = 0, mask_changes = 0;
    std::uint32_t last_mask = 0;
    std::string report;
    for (int k = 0; k < steps; ++k) {
        const QpProblem<N, M> p = gen(k);
        warm_solver.solve(p, warm, true);
        fleet::test::TestedQp<N, M> cold_solver;
        cold_solver.solve(p, cold, false);
        it_warm += warm.iterations;
        it_cold += cold.iterations;
        if (k > 0 && cold.active_mask != last_mask) ++mask_changes;
        last_mask = cold.active_mask;
        std::string why = check_optimal(p, warm);
        const ref::Problem rp = to_reference(p);
        const double d = scaled_distance(warm, u_of(cold));
        const double tol = u_tolerance(cond_of(rp), ref::solve_by_enumeration(rp).basis_cond);
        if (!(d <= tol)) why += format("\n  warm and cold u differ by %.3g scaled", d) + "\n  cold " + describe_solution(cold);
        if (cold.status != QpStatus::Optimal) why += "\n  cold not optimal: " + describe_solution(cold);
        if (!why.empty()) {
            if (failed < 5) report += format("\n[step %d]", k) + why;
            ++failed;
        }
    }
    const std::string summary = format("%s: %d of %d steps failed; iterations warm %ld, cold %ld; %d active-set changes",
                                       label, failed, steps, it_warm, it_cold, mask_changes);
    CHECK_TEXT(failed == 0, (summary + report).c_str());
    CHECK_TEXT(it_warm <= it_cold, summary.c_str());
    CHECK_TEXT(mask_changes >= 10, summary.c_str());  // the sequence does exercise the warm repair
}

}  // namespace

TEST(QpWarmStart, SmoothSequenceSameSolutionsFewerIterations) {
    warm_matches_cold<4, 12>(drifting_problem, 1000, "drifting <4,12>");
}

TEST(QpWarmStart, RowsCountChangeAndUnrelatedProblems) {
    // the warm set of one problem offered to problems with other rows counts and to
    // unrelated random ones of the same size: always the cold answer
    fleet::test::TestedQp<3, 20> solver;
    QpSolution<3, 20> warm, cold;
    int failed = 0;
    std::string report;
    for (std::uint32_t seed = 9000; seed < 9400; ++seed) {
        Instance<3, 20> inst = make_instance<3, 20>(seed);
        if (inst.kind == Kind::Infeasible) continue;
        for (int rows : {inst.p.rows, inst.p.rows / 2}) {
            QpProblem<3, 20> p = inst.p;
            p.rows = rows;
            solver.solve(p, warm, true);
            fleet::test::TestedQp<3, 20> fresh;
            fresh.solve(p, cold, false);
            std::string why = check_optimal(p, warm);
            const ref::Solution e = ref::solve_by_enumeration(to_reference(p));
            const double d = scaled_distance(warm, u_of(cold));
            if (!(d <= u_tolerance(inst.cond, e.basis_cond))) why += format("\n  warm/cold differ by %.3g", d);
            if (!why.empty()) {
                if (failed < 5) report += format("\n[seed %u rows %d]", seed, rows) + why;
                ++failed;
            }
        }
    }
    CHECK_TEXT(failed == 0, (format("%d solves failed", failed) + report).c_str());
}

// ---------------------------------------------------------------------------------------

TEST_GROUP(QpAllocation){};

TEST(QpAllocation, NoAllocationAcross1000Solves) {
    std::vector<QpProblem<3, 20>> small;
    std::vector<QpProblem<4, 20>> large;
    for (std::uint32_t k = 0; k < 500; ++k) {
        small.push_back(make_instance<3, 20>(11000u + k).p);
        large.push_back(make_instance<4, 20>(12000u + k).p);
    }
    small[7].H(0, 0) = std::numeric_limits<float>::quiet_NaN();  // invalid input path too
    fleet::test::TestedQp<3, 20> s3;
    fleet::test::TestedQp<4, 20> s4;
    QpSolution<3, 20> o3;
    QpSolution<4, 20> o4;
    int statuses[4] = {0, 0, 0, 0};
    fleet::test::AllocationWindow window;
    for (std::size_t k = 0; k < 500; ++k) {
        s3.solve(small[k], o3, (k & 1) != 0);
        s4.solve(large[k], o4, true);
        ++statuses[static_cast<int>(o3.status)];
        ++statuses[static_cast<int>(o4.status)];
    }
    const std::uint64_t allocations = window.allocations();
    LONGS_EQUAL(0, allocations);
    CHECK(statuses[0] > 700 && statuses[1] > 50 && statuses[3] >= 1);
}
