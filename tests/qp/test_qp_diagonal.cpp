// DiagonalQp3 against the general solver DenseQp<3, M> (the rest of the battery runs on it
// in test_qp_diagonal, test_qp with FLEET_QP_TESTED=diagonal, see tested_qp.hpp): on UGV-shaped instances (paper eq. 21-22),
// including nearly dependent rows, both give the optimum to a stated float tolerance and
// the special case handles them itself; where it does not apply (H not diagonal) or cannot
// certify (infeasible, invalid input) the result is the general solver's, status and u.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>

#include "planner/qp/dense_qp.hpp"
#include "planner/qp/diagonal_qp3.hpp"
#include "qp_checks.hpp"
#include "qp_instances.hpp"
#include "qp_reference.hpp"
#include "tested_qp.hpp"

// CppUTest last: its new/malloc macros must not reach the standard headers.
#include "CppUTest/TestHarness.h"

namespace {

namespace ref = fleet::test::qp_reference;
using namespace fleet::test::qp_instances;
using namespace fleet::test::qp_checks;
using fleet::planner::qp::DiagonalQp3;
using fleet::planner::qp::QpPath;

constexpr int kRows = 16;
using Problem = QpProblem<3, kRows>;
using Solution = QpSolution<3, kRows>;

/// The two solvers may differ by their rounding: each is within u_tolerance of the double
/// enumeration (qp_checks.hpp), so of each other within twice that.
double agreement_tolerance(const ref::Problem& rp, const ref::Solution& e) {
    return 2.0 * u_tolerance(cond_of(rp), e.basis_cond);
}

struct Tally {
    int checked = 0, failed = 0, diagonal_path = 0;
    double worst = 0.0;
    std::string report;
};

/// Both solvers on p: the special case Optimal and passing check_optimal, within
/// agreement_tolerance of DenseQp (cold and warm from the previous instance).
void compare(const Problem& p, DiagonalQp3<kRows>& warm_solver, std::uint32_t seed, Tally& t) {
    fleet::planner::qp::DenseQp<3, kRows> general;
    DiagonalQp3<kRows> cold_solver;
    Solution g, d, w;
    general.solve(p, g, false);
    cold_solver.solve(p, d, false);
    warm_solver.solve(p, w, true);
    ++t.checked;
    t.diagonal_path += cold_solver.last_path() == QpPath::Diagonal ? 1 : 0;
    std::string why = check_optimal(p, d);
    const std::string why_warm = check_optimal(p, w);
    if (!why_warm.empty()) why += "\n  (warm)" + why_warm;
    const ref::Problem rp = to_reference(p);
    const ref::Solution e = ref::solve_by_enumeration(rp);
    const double tol = agreement_tolerance(rp, e);
    for (const Solution* s : {&d, &w}) {
        const double dist = scaled_distance(*s, u_of(g));
        t.worst = std::max(t.worst, dist);
        if (!(dist <= tol)) why += format("\n  differs from DenseQp by %.3g scaled (> %.3g); DenseQp ", dist, tol) + describe_solution(g);
    }
    if (!why.empty()) {
        if (t.failed < 5) t.report += format("\n[seed %u]", seed) + why;
        ++t.failed;
    }
}

void run_ugv(std::uint32_t first_seed, int count, int vehicles, bool near, const char* what) {
    Tally t;
    DiagonalQp3<kRows> warm_solver;
    for (int k = 0; k < count; ++k) {
        const std::uint32_t seed = first_seed + static_cast<std::uint32_t>(k);
        std::mt19937 rng(seed);
        const Problem p = ugv_instance<kRows>(rng, vehicles, near);
        compare(p, warm_solver, seed, t);
    }
    const std::string label = format("%s: %d of %d failed, %d solved by the special case, worst distance to DenseQp %.3g",
                                     what, t.failed, t.checked, t.diagonal_path, t.worst);
    CHECK_TEXT(t.failed == 0, (label + t.report).c_str());
    // Feasible UGV instances are the special case's own: at most 1 % may go to the fallback.
    CHECK_TEXT(t.diagonal_path * 100 >= t.checked * 99, label.c_str());
}

}  // namespace

TEST_GROUP(QpDiagonal){};

// This group runs only in test_qp_diagonal, where the battery's N = 3 instances must reach the
// special case itself: a wrong FLEET_QP_TESTED or a wrapper that always chose DenseQp would
// leave DiagonalQp3 untested by the battery and every other test still passing.
TEST(QpDiagonal, TheBatteryRunsOnTheSpecialCase) {
    CHECK_TRUE(fleet::test::tested_qp_is_diagonal());
    std::mt19937 rng(30000000u);
    fleet::test::TestedQp<3, kRows> tested;
    Solution out;
    for (int k = 0; k < 20; ++k) {
        const Problem p = ugv_instance<kRows>(rng, 8, false);
        CHECK(tested.solve(p, out) == QpStatus::Optimal);
        CHECK_TRUE(tested.last_solved_diagonally());
    }
}

TEST(QpDiagonal, EqualsTheGeneralSolverOnUgvInstancesM8) { run_ugv(31000000u, 3000, 0, false, "UGV M = 8"); }

TEST(QpDiagonal, EqualsTheGeneralSolverWithVehicleRows) { run_ugv(32000000u, 3000, 8, false, "UGV M = 16"); }

TEST(QpDiagonal, EqualsTheGeneralSolverOnNearlyDependentRows) {
    run_ugv(33000000u, 2000, 0, true, "nearly dependent CBF rows");
    run_ugv(34000000u, 2000, 8, true, "nearly dependent CBF and vehicle rows");
}

TEST(QpDiagonal, NonDiagonalHGoesToTheGeneralSolver) {
    std::mt19937 rng(35000000u);
    Problem p = ugv_instance<kRows>(rng, 8, false);
    p.H(0, 1) = p.H(1, 0) = 0.5f;
    DiagonalQp3<kRows> s;
    fleet::planner::qp::DenseQp<3, kRows> general;
    Solution d, g;
    s.solve(p, d, false);
    general.solve(p, g, false);
    CHECK(s.last_path() == QpPath::General);
    CHECK(d.status == g.status);
    for (int k = 0; k < 3; ++k) CHECK(d.u(k) == g.u(k));
    // and back to the special case when H is diagonal again
    p.H(0, 1) = p.H(1, 0) = 0.0f;
    s.solve(p, d, false);
    CHECK(s.last_path() == QpPath::Diagonal);
    CHECK_TEXT(check_optimal(p, d).empty(), check_optimal(p, d).c_str());
}

TEST(QpDiagonal, InfeasibleAndInvalidInputKeepTheGeneralStatus) {
    std::mt19937 rng(36000000u);
    const Problem base = ugv_instance<kRows>(rng, 0, false);
    DiagonalQp3<kRows> s;
    Solution d;
    // contradicting hard rows: u_x + u_y >= 1 and -u_x - u_y >= 0
    Problem p = base;
    p.A.row(p.rows) << 1.0f, 1.0f, 0.0f;
    p.b(p.rows++) = 1.0f;
    p.A.row(p.rows) << -1.0f, -1.0f, 0.0f;
    p.b(p.rows++) = 0.0f;
    CHECK(s.solve(p, d) == QpStatus::Infeasible);
    CHECK(u_finite(d));
    // an empty box: u_x >= 3 with u_x <= umax
    p = base;
    p.A.row(p.rows) << 1.0f, 0.0f, 0.0f;
    p.b(p.rows++) = 3.0f;
    CHECK(s.solve(p, d) == QpStatus::Infeasible);
    CHECK(u_finite(d));
    // NaN in a used row, in f; H not positive definite
    p = base;
    p.A(0, 1) = std::nanf("");
    CHECK(s.solve(p, d) == QpStatus::InvalidInput);
    CHECK(u_finite(d));
    p = base;
    p.f(0) = INFINITY;
    CHECK(s.solve(p, d) == QpStatus::InvalidInput);
    p = base;
    p.H(2, 2) = 0.0f;
    CHECK(s.solve(p, d) == QpStatus::InvalidInput);
    CHECK(s.last_path() == QpPath::General);
    // and the next good problem is the special case's again
    CHECK(s.solve(base, d) == QpStatus::Optimal);
    CHECK(s.last_path() == QpPath::Diagonal);
}

TEST(QpDiagonal, RowsWrittenAtAnyScaleGiveTheSameOptimum) {
    // A row and any positive multiple of it are the same constraint. Rows scaled by 3e-20 and
    // 1e-19 (|a_i / sqrt(h)|^2 near FLT_MIN, so the "unit" normal is visibly shorter than 1)
    // and by up to 1e17 must give the optimum of the rows as written, from the special case
    // or its fallback.
    std::mt19937 rng(37000000u);
    int failed = 0;
    std::string report;
    for (int k = 0; k < 400; ++k) {
        const Problem base = ugv_instance<kRows>(rng, 8, false);
        for (const float scale : {3e-20f, 1e-19f, 1e-12f, 1e12f, 1e17f}) {
            Problem p = base;
            const int row = k % p.rows;
            p.A.row(row) *= scale;
            p.b(row) *= scale;
            DiagonalQp3<kRows> s;
            Solution d, g;
            s.solve(p, d, false);
            fleet::planner::qp::DenseQp<3, kRows> general;
            general.solve(base, g, false);
            const ref::Problem rp = to_reference(base);
            const ref::Solution e = ref::solve_by_enumeration(rp);
            const double dist = scaled_distance(d, u_of(g));
            if (d.status != g.status || !(dist <= agreement_tolerance(rp, e))) {
                if (++failed <= 5)
                    report += format("\n[instance %d, row %d x %g] status %s, distance to the unscaled optimum %.3g", k,
                                     row, static_cast<double>(scale), fleet::planner::qp::qp_status_name(d.status), dist);
            }
        }
    }
    CHECK_TEXT(failed == 0, (format("%d of 2000 scaled problems differ", failed) + report).c_str());
}

namespace {

/// The straight-line path against the general active-set loop of the same solver: same
/// active set, same iterations, u and lambda equal to a few float ulps (bit for bit where the
/// compiler contracts neither path into fused multiply-adds, as on x86-64).
struct PathTally {
    int checked = 0, failed = 0, straight = 0;
    std::string report;
};

void compare_paths(const Problem& p, std::uint32_t seed, PathTally& t) {
    DiagonalQp3<kRows> with_path, loop_only;
    loop_only.set_straight_line(false);
    Solution a, b;
    const auto sa = with_path.solve(p, a, false);
    const auto sb = loop_only.solve(p, b, false);
    ++t.checked;
    t.straight += static_cast<int>(with_path.straight_line_solves());
    CHECK_EQUAL(0u, loop_only.straight_line_solves());
    double scale = 0.0;
    for (int k = 0; k < 3; ++k) scale = std::max(scale, std::fabs(static_cast<double>(b.u(k))));
    double lscale = 0.0;
    for (int i = 0; i < p.rows; ++i) lscale = std::max(lscale, std::fabs(static_cast<double>(b.lambda(i))));
    const double ulps = 4.0 * 1.1920929e-7;
    std::string why;
    if (sa != sb || a.active_mask != b.active_mask || a.iterations != b.iterations || a.active_count != b.active_count)
        why += format("\n  status %d/%d mask %#x/%#x iterations %d/%d", static_cast<int>(sa), static_cast<int>(sb), a.active_mask,
                      b.active_mask, a.iterations, b.iterations);
    for (int k = 0; k < 3; ++k)
        if (!(std::fabs(static_cast<double>(a.u(k)) - b.u(k)) <= ulps * scale)) why += format("\n  u(%d) %.9g vs %.9g", k, a.u(k), b.u(k));
    for (int i = 0; i < p.rows; ++i)
        if (!(std::fabs(static_cast<double>(a.lambda(i)) - b.lambda(i)) <= ulps * lscale))
            why += format("\n  lambda(%d) %.9g vs %.9g", i, a.lambda(i), b.lambda(i));
    if (!why.empty()) {
        if (t.failed < 5) t.report += format("\n[seed %u]", seed) + why;
        ++t.failed;
    }
}

}  // namespace

TEST(QpDiagonal, TheStraightLinePathIsTheActiveSetLoopShortened) {
    PathTally ugv, vehicles, near, random;
    for (int k = 0; k < 3000; ++k) {
        {
            std::mt19937 rng(33000000u + static_cast<std::uint32_t>(k));
            compare_paths(ugv_instance<kRows>(rng, 0, false), 33000000u + k, ugv);
        }
        {
            std::mt19937 rng(36000000u + static_cast<std::uint32_t>(k));
            compare_paths(ugv_instance<kRows>(rng, 8, false), 36000000u + k, vehicles);
        }
        std::mt19937 rng(34000000u + static_cast<std::uint32_t>(k));
        compare_paths(ugv_instance<kRows>(rng, 8, true), 34000000u + k, near);
    }
    for (std::uint32_t seed = 35000000u; seed < 35004000u; ++seed) {
        auto inst = make_instance<3, kRows>(seed);
        for (int r = 0; r < 3; ++r)  // the diagonal of H only: the special case's own problems
            for (int c = 0; c < 3; ++c)
                if (r != c) inst.p.H(r, c) = 0.0f;
        compare_paths(inst.p, seed, random);
    }
    for (const auto* t : {&ugv, &vehicles, &near, &random}) {
        const std::string label = format("%d of %d differ, %d finished on the straight line", t->failed, t->checked, t->straight);
        CHECK_TEXT(t->failed == 0, (label + t->report).c_str());
        // Both ways are exercised: most solves end on the line, some go on in the loop.
        CHECK_TEXT(t->straight > 0 && t->straight < t->checked, label.c_str());
    }
    // The UGV's own instances (3 obstacle rows, box, slack): the line is the common case
    // (2 555 of 3 000 when written; 1 653 of 3 000 with 8 vehicle rows, which drop more often).
    CHECK_TEXT(ugv.straight * 10 >= ugv.checked * 8, format("UGV: %d of %d on the straight line", ugv.straight, ugv.checked).c_str());
}

TEST(QpDiagonal, TheWarmStraightLineIsTheWarmLoopShortened) {
    // Smooth sequences (f and b drifting a little per step, as a controller's QP does), solved
    // warm by both ways from their own previous results.
    int steps = 0, failed = 0, straight = 0;
    std::string report;
    for (std::uint32_t seed = 37000000u; seed < 37000200u; ++seed) {
        std::mt19937 rng(seed);
        Problem p = ugv_instance<kRows>(rng, seed % 2 == 0 ? 0 : 8, false);
        DiagonalQp3<kRows> with_path, loop_only;
        loop_only.set_straight_line(false);
        for (int k = 0; k < 40; ++k, ++steps) {
            for (int c = 0; c < 2; ++c) p.f(c) += static_cast<float>(uniform(rng, -0.05, 0.05));
            for (int i = 0; i < 3; ++i) p.b(i) += static_cast<float>(uniform(rng, -0.01, 0.01));
            Solution a, b;
            const std::uint32_t before = with_path.straight_line_solves();
            with_path.solve(p, a, true);
            loop_only.solve(p, b, true);
            straight += static_cast<int>(with_path.straight_line_solves() - before);
            bool same = a.status == b.status && a.active_mask == b.active_mask && a.iterations == b.iterations;
            for (int c = 0; c < 3; ++c) same = same && std::fabs(a.u(c) - b.u(c)) <= 1e-6f * (1.0f + std::fabs(b.u(c)));
            for (int i = 0; i < p.rows; ++i) same = same && std::fabs(a.lambda(i) - b.lambda(i)) <= 1e-6f * (1.0f + std::fabs(b.lambda(i)));
            if (!same) {
                if (failed < 5) report += format("\n[seed %u step %d] mask %#x/%#x u0 %.9g/%.9g", seed, k, a.active_mask, b.active_mask, a.u(0), b.u(0));
                ++failed;
            }
        }
    }
    const std::string label = format("%d of %d warm steps differ, %d finished on the straight line", failed, steps, straight);
    CHECK_TEXT(failed == 0, (label + report).c_str());
    CHECK_TEXT(straight > 0 && straight < steps, label.c_str());  // both ways exercised
}

namespace {

/// p in a problem sized for M rows (its rows, the rest zero).
template <int M>
QpProblem<3, M> resized(const Problem& p) {
    QpProblem<3, M> q;
    q.H = p.H;
    q.f = p.f;
    q.A.setZero();
    q.b.setZero();
    for (int i = 0; i < p.rows; ++i) {
        q.A.row(i) = p.A.row(i);
        q.b(i) = p.b(i);
    }
    q.rows = p.rows;
    return q;
}

/// Same status, active set, iterations, path, and u and lambda bit for bit.
template <int M>
bool same_bits(const Solution& a, const QpSolution<3, M>& b, int rows) {
    bool same = a.status == b.status && a.active_mask == b.active_mask && a.iterations == b.iterations &&
                a.active_count == b.active_count;
    for (int k = 0; k < 3; ++k) same = same && std::memcmp(&a.u(k), &b.u(k), sizeof(float)) == 0;
    for (int i = 0; i < rows; ++i) same = same && std::memcmp(&a.lambda(i), &b.lambda(i), sizeof(float)) == 0;
    return same;
}

}  // namespace

TEST(QpDiagonal, TheVectorRowLoopsAreTheScalarOnes) {
    // kRows = 16 runs the row loops four rows a vector where the host has SSE2; 17 rows (not a
    // multiple of 4) runs the scalar loops, the Cortex-M4F's. Same operations, so the same
    // result bit for bit, cold and warm, on UGV-shaped, nearly dependent and random instances
    // and on invalid ones (a NaN or inf in a used row).
    int checked = 0, failed = 0;
    std::string report;
    DiagonalQp3<kRows> vec_warm;
    DiagonalQp3<17> scalar_warm;
    for (std::uint32_t seed = 38000000u; seed < 38004000u; ++seed) {
        std::mt19937 rng(seed);
        Problem p;
        switch (seed % 4) {
            case 0: p = ugv_instance<kRows>(rng, 0, false); break;
            case 1: p = ugv_instance<kRows>(rng, 8, false); break;
            case 2: p = ugv_instance<kRows>(rng, 8, true); break;
            default: {
                p = make_instance<3, kRows>(seed).p;
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c)
                        if (r != c) p.H(r, c) = 0.0f;
            }
        }
        if (seed % 97 == 0 && p.rows > 0) p.A(static_cast<int>(seed % static_cast<std::uint32_t>(p.rows)), 1) = std::nanf("");
        if (seed % 89 == 0 && p.rows > 0) p.b(static_cast<int>(seed % static_cast<std::uint32_t>(p.rows))) = INFINITY;
        const auto q = resized<17>(p);
        DiagonalQp3<kRows> vec_cold;
        DiagonalQp3<17> scalar_cold;
        Solution a, aw;
        QpSolution<3, 17> b, bw;
        vec_cold.solve(p, a, false);
        scalar_cold.solve(q, b, false);
        vec_warm.solve(p, aw, true);
        scalar_warm.solve(q, bw, true);
        ++checked;
        const bool same = same_bits(a, b, p.rows) && same_bits(aw, bw, p.rows) && vec_cold.last_path() == scalar_cold.last_path();
        if (!same) {
            if (failed < 5)
                report += format("\n[seed %u] cold mask %#x/%#x it %d/%d u0 %.9g/%.9g; warm mask %#x/%#x u0 %.9g/%.9g", seed, a.active_mask,
                                 b.active_mask, a.iterations, b.iterations, a.u(0), b.u(0), aw.active_mask, bw.active_mask, aw.u(0), bw.u(0));
            ++failed;
        }
    }
    CHECK_TEXT(failed == 0, (format("%d of %d differ", failed, checked) + report).c_str());
}

TEST(QpDiagonal, AfterADropTheResultIsRefinedOnItsActiveSet) {
    // A drop is a partial step, and its rounding would stay in v. Solves that dropped a row
    // (more iterations than active rows) are refined on their final active set: u within 4
    // float epsilons (scaled) of the double enumeration, as a direct solve there. (Unrefined, the
    // worst of these 500-odd solves was 9.2e-7 when this test was written; refined 2.1e-7.)
    int dropped = 0, failed = 0;
    double worst = 0.0;
    std::string report;
    const double bound = 4.0 * 1.1920929e-7;
    for (std::uint32_t seed = 39000000u; seed < 39006000u; ++seed) {
        std::mt19937 rng(seed);
        const Problem p = ugv_instance<kRows>(rng, 8, seed % 2 == 0);
        DiagonalQp3<kRows> s;
        Solution d;
        if (s.solve(p, d, false) != QpStatus::Optimal || d.iterations <= d.active_count) continue;
        ++dropped;
        const ref::Solution e = ref::solve_by_enumeration(to_reference(p));
        const double dist = scaled_distance(d, e.u);
        worst = std::max(worst, dist);
        if (!(dist <= bound) && failed++ < 5) report += format("\n[seed %u] %.3g from the enumeration", seed, dist);
    }
    const std::string label = format("%d of %d solves with a drop beyond %.3g (worst %.3g)", failed, dropped, bound, worst);
    CHECK_TEXT(failed == 0, (label + report).c_str());
    CHECK_TEXT(dropped >= 100, label.c_str());
}
