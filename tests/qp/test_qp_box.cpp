// DiagonalQp3's box solve (QpBoxProblem3: lo <= u <= hi beside the rows) against the same
// problem written as rows: the bounds as rows e_k u >= lo_k and -e_k u >= -hi_k, checked by
// the scaled KKT checker and the double enumeration (qp_checks.hpp) and compared with DenseQp;
// absent bounds change nothing, the vector bound slots are the scalar ones bit for bit, warm
// starts survive a bound that goes away, bad bounds get the general solver's status, and no
// box solve allocates.
// Group QpDiagonalBox: runs with QpDiagonal in test_qp_diagonal.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "planner/qp/dense_qp.hpp"
#include "planner/qp/diagonal_qp3.hpp"
#include "qp_checks.hpp"
#include "qp_instances.hpp"
#include "qp_reference.hpp"

// CppUTest last: its new/malloc macros must not reach the standard headers.
#include "CppUTest/TestHarness.h"

namespace {

namespace ref = fleet::test::qp_reference;
using namespace fleet::test::qp_instances;
using namespace fleet::test::qp_checks;
using fleet::planner::qp::DiagonalQp3;
using fleet::planner::qp::QpBoxProblem3;
using fleet::planner::qp::QpBoxSolution3;
using fleet::planner::qp::QpPath;

constexpr int kRows = 16;
constexpr int kAllRows = kRows + 6;
constexpr float kInf = std::numeric_limits<float>::infinity();
using BoxProblem = QpBoxProblem3<kRows>;
using BoxSolution = QpBoxSolution3<kRows>;
using RowProblem = QpProblem<3, kAllRows>;
using RowSolution = QpSolution<3, kAllRows>;

/// The box problem as rows: its rows, then a row per bound that is not infinite.
struct RowForm {
    RowProblem p;
    int row_of[6] = {-1, -1, -1, -1, -1, -1};  ///< lo 0..2, hi 3..5
};

RowForm as_rows(const BoxProblem& b) {
    RowForm f;
    f.p.H = b.H;
    f.p.f = b.f;
    f.p.A.setZero();
    f.p.b.setZero();
    int r = 0;
    for (; r < b.rows; ++r) {
        f.p.A.row(r) = b.A.row(r);
        f.p.b(r) = b.b(r);
    }
    for (int k = 0; k < 3; ++k) {
        if (b.lo(k) != -kInf) {
            f.row_of[k] = r;
            f.p.A(r, k) = 1.0f;
            f.p.b(r++) = b.lo(k);
        }
        if (b.hi(k) != kInf) {
            f.row_of[3 + k] = r;
            f.p.A(r, k) = -1.0f;
            f.p.b(r++) = -b.hi(k);
        }
    }
    f.p.rows = r;
    return f;
}

/// The box solution in the row form's terms (its bound multipliers on the bound rows); an
/// absent bound reported active or with a multiplier goes to `why`.
RowSolution as_rows(const BoxSolution& s, const RowForm& f, int rows, std::string& why) {
    RowSolution out;
    out.u = s.u;
    out.status = s.status;
    out.iterations = s.iterations;
    out.active_count = s.active_count;
    out.lambda.setZero();
    out.active_mask = s.active_mask;
    for (int i = 0; i < rows; ++i) out.lambda(i) = s.lambda(i);
    for (int k = 0; k < 6; ++k) {
        const bool active = (s.bound_mask >> k & 1u) != 0u;
        const float l = k < 3 ? s.lambda_lo(k) : s.lambda_hi(k - 3);
        if (f.row_of[k] < 0) {
            if (active || l != 0.0f) why += format("\n  absent bound %d reported active (multiplier %.9g)", k, l);
            continue;
        }
        out.lambda(f.row_of[k]) = l;
        if (active) out.active_mask |= 1u << static_cast<unsigned>(f.row_of[k]);
    }
    return out;
}

/// A UGV-shaped box problem (paper eq. 21-22): ugv_instance's (qp_instances.hpp) CBF and
/// vehicle rows as rows, its velocity box and delta >= 0 as bounds; with `rate`, the box
/// meets a rate box |u_k - last_k| <= dv that keeps 0 inside (the vehicle rows hold at
/// u_xy = 0).
BoxProblem ugv_box(std::mt19937& rng, int vehicles, bool near, bool rate) {
    const QpProblem<3, kRows> rows = ugv_instance<kRows>(rng, vehicles, near);
    BoxProblem p;
    p.H = rows.H;
    p.f = rows.f;
    p.A.setZero();
    p.b.setZero();
    int r = 0;
    for (int i = 0; i < rows.rows; ++i) {
        if (i >= 3 && i < 8) continue;  // box rows 3..6, delta 7
        p.A.row(r) = rows.A.row(i);
        p.b(r++) = rows.b(i);
    }
    p.rows = r;
    p.lo << rows.b(3), rows.b(5), rows.b(7);  // +u_x >= b_3, +u_y >= b_5, delta >= b_7
    p.hi << -rows.b(4), -rows.b(6), kInf;
    for (int k = 0; rate && k < 2; ++k) {
        const float dv = static_cast<float>(uniform(rng, 0.05, 1.0)), last = static_cast<float>(uniform(rng, -dv, dv));
        p.lo(k) = std::max(p.lo(k), last - dv);
        p.hi(k) = std::min(p.hi(k), last + dv);
    }
    return p;
}

/// A random diagonal-H problem from the battery's generator (rows of every kind) with random
/// bounds around its feasible point x0 (so that they bind but keep it feasible): each absent,
/// one-sided or both, some tight (lo = hi).
BoxProblem random_box(std::uint32_t seed) {
    auto inst = make_instance<3, kRows>(seed);
    BoxProblem p;
    static_cast<QpProblem<3, kRows>&>(p) = inst.p;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            if (r != c) p.H(r, c) = 0.0f;
    std::mt19937 rng(seed ^ 0x5bd1e995u);
    for (int k = 0; k < 3; ++k) {
        const double x = inst.x0[static_cast<std::size_t>(k)];
        const bool tight = chance(rng, 0.1);
        const float lo = static_cast<float>(x - (tight ? 0.0 : uniform(rng, 0.0, 3.0)));
        const float hi = static_cast<float>(x + (tight ? 0.0 : uniform(rng, 0.0, 3.0)));
        switch (uniform_int(rng, 0, 3)) {
            case 0: break;  // none
            case 1: p.lo(k) = lo; break;
            case 2: p.hi(k) = hi; break;
            default: p.lo(k) = lo, p.hi(k) = hi;
        }
    }
    return p;
}

struct Tally {
    int checked = 0, failed = 0, diagonal = 0, infeasible = 0, degenerate = 0;
    std::string report;
    void fail(std::uint32_t seed, const std::string& why) {
        if (failed++ < 5) report += format("\n[seed %u]", seed) + why;
    }
};

/// The box solve, cold and warm, against the row form: the reference's optimum and KKT, and
/// DenseQp on the rows (same status; u within twice the float tolerance).
void check_box(const BoxProblem& p, DiagonalQp3<kRows>& warm_solver, std::uint32_t seed, Tally& t) {
    const RowForm f = as_rows(p);
    fleet::planner::qp::DenseQp<3, kAllRows> general;
    RowSolution g;
    general.solve(f.p, g, false);
    DiagonalQp3<kRows> cold_solver;
    BoxSolution d, w;
    cold_solver.solve(p, d, false);
    warm_solver.solve(p, w, true);
    ++t.checked;
    t.diagonal += cold_solver.last_path() == QpPath::Diagonal ? 1 : 0;
    std::string why;
    if (g.status != QpStatus::Optimal) {  // the generator's rows may contradict the bounds
        ++t.infeasible;
        if (d.status != g.status || w.status != g.status)
            why += format("\n  status %s / %s (warm), DenseQp %s", qp_status_name(d.status), qp_status_name(w.status),
                          qp_status_name(g.status));
        if (!u_finite(d) || !u_finite(w)) why += "\n  u not finite";
    } else {
        const ref::Problem rp = to_reference(f.p);
        const ref::Solution e = ref::solve_by_enumeration(rp);
        // Tight bounds on rows tight at x0 make degenerate vertices (more than 3 rows active)
        // where the enumeration finds no basis: there the scaled KKT residuals judge, and
        // DenseQp within kUTol.
        const bool degenerate = e.status != ref::Status::Optimal;
        const double tol = degenerate ? 2.0 * kUTol : 2.0 * u_tolerance(cond_of(rp), e.basis_cond);
        for (const BoxSolution* s : {&d, &w}) {
            const RowSolution r = as_rows(*s, f, p.rows, why);
            if (degenerate) {
                why += check_contract(f.p, r);
                const std::vector<double> u = u_of(r), l = lambda_of(r, rp.m);
                const ref::Residuals res = ref::kkt_residuals(rp, u.data(), l.data());
                if (r.status != QpStatus::Optimal || !(res.max() <= kKktTol))
                    why += format("\n  %s, scaled KKT residuals %.3g (degenerate)", qp_status_name(r.status), res.max());
            } else {
                why += check_optimal(f.p, r);
            }
            const double dist = scaled_distance(r, u_of(g));
            if (!(dist <= tol)) why += format("\n  differs from DenseQp on the rows by %.3g scaled (> %.3g)", dist, tol);
        }
        t.degenerate += degenerate ? 1 : 0;
    }
    if (!why.empty()) t.fail(seed, why);
}

void expect_clean(const Tally& t, const char* what, bool all_diagonal) {
    const std::string label = format("%s: %d of %d failed, %d solved by the special case, %d infeasible, %d degenerate",
                                     what, t.failed, t.checked, t.diagonal, t.infeasible, t.degenerate);
    CHECK_TEXT(t.failed == 0, (label + t.report).c_str());
    if (all_diagonal) CHECK_TEXT(t.diagonal * 100 >= t.checked * 99, label.c_str());
}

}  // namespace

TEST_GROUP(QpDiagonalBox){};

TEST(QpDiagonalBox, UgvBoxesAreTheirRows) {
    Tally plain, vehicles, near, rate;
    DiagonalQp3<kRows> w0, w1, w2, w3;
    for (std::uint32_t k = 0; k < 2000; ++k) {
        std::mt19937 r0(41000000u + k), r1(42000000u + k), r2(43000000u + k), r3(44000000u + k);
        check_box(ugv_box(r0, 0, false, false), w0, 41000000u + k, plain);
        check_box(ugv_box(r1, 8, false, false), w1, 42000000u + k, vehicles);
        check_box(ugv_box(r2, 8, true, false), w2, 43000000u + k, near);
        check_box(ugv_box(r3, 8, false, true), w3, 44000000u + k, rate);
    }
    expect_clean(plain, "UGV box", true);
    expect_clean(vehicles, "UGV box, 8 vehicle rows", true);
    expect_clean(near, "UGV box, nearly dependent rows", true);
    expect_clean(rate, "UGV velocity and rate box", true);
}

TEST(QpDiagonalBox, RandomBoundsOnTheBatteryProblemsAreTheirRows) {
    Tally t;
    DiagonalQp3<kRows> warm;
    for (std::uint32_t seed = 45000000u; seed < 45004000u; ++seed) check_box(random_box(seed), warm, seed, t);
    expect_clean(t, "random rows and bounds", false);
    // the generator makes both kinds: solved problems and contradictions
    CHECK_TEXT(t.infeasible > 0 && t.infeasible < t.checked / 2, format("%d of %d infeasible", t.infeasible, t.checked).c_str());
}

TEST(QpDiagonalBox, AbsentBoundsChangeNothing) {
    // lo = -inf, hi = +inf everywhere: the rows' solve, bit for bit, cold and warm.
    DiagonalQp3<kRows> plain_warm, box_warm;
    int failed = 0;
    for (std::uint32_t seed = 46000000u; seed < 46002000u; ++seed) {
        std::mt19937 rng(seed);
        BoxProblem p = ugv_box(rng, seed % 2 == 0 ? 0 : 8, false, false);
        p.lo.setConstant(-kInf);
        p.hi.setConstant(kInf);
        const QpProblem<3, kRows>& rows = p;
        DiagonalQp3<kRows> plain, box;
        QpSolution<3, kRows> a, aw;
        BoxSolution b, bw;
        plain.solve(rows, a, false);
        box.solve(p, b, false);
        plain_warm.solve(rows, aw, true);
        box_warm.solve(p, bw, true);
        bool same = a.status == b.status && a.active_mask == b.active_mask && a.iterations == b.iterations &&
                    aw.active_mask == bw.active_mask && b.bound_mask == 0 && bw.bound_mask == 0;
        for (int k = 0; k < 3; ++k)
            same = same && std::memcmp(&a.u(k), &b.u(k), sizeof(float)) == 0 && std::memcmp(&aw.u(k), &bw.u(k), sizeof(float)) == 0;
        failed += same ? 0 : 1;
    }
    CHECK_EQUAL(0, failed);
}

TEST(QpDiagonalBox, TheVectorBoundSlotsAreTheScalarOnes) {
    // 16 rows run the vector row loops and bound slots where the host has SSE2; 17 the scalar
    // ones (the Cortex-M4F's): the same result bit for bit, cold and warm.
    DiagonalQp3<kRows> vec_warm;
    DiagonalQp3<17> scalar_warm;
    int failed = 0, checked = 0;
    std::string report;
    for (std::uint32_t seed = 47000000u; seed < 47003000u; ++seed, ++checked) {
        std::mt19937 rng(seed);
        const BoxProblem p = seed % 3 == 0 ? random_box(seed) : ugv_box(rng, seed % 2 == 0 ? 0 : 8, seed % 5 == 0, seed % 7 < 3);
        QpBoxProblem3<17> q;
        q.H = p.H;
        q.f = p.f;
        q.A.setZero();
        q.b.setZero();
        for (int i = 0; i < p.rows; ++i) {
            q.A.row(i) = p.A.row(i);
            q.b(i) = p.b(i);
        }
        q.rows = p.rows;
        q.lo = p.lo;
        q.hi = p.hi;
        DiagonalQp3<kRows> vec;
        DiagonalQp3<17> scalar;
        BoxSolution a, aw;
        QpBoxSolution3<17> b, bw;
        vec.solve(p, a, false);
        scalar.solve(q, b, false);
        vec_warm.solve(p, aw, true);
        scalar_warm.solve(q, bw, true);
        bool same = a.status == b.status && a.active_mask == b.active_mask && a.bound_mask == b.bound_mask &&
                    a.iterations == b.iterations && aw.active_mask == bw.active_mask && aw.bound_mask == bw.bound_mask &&
                    vec.last_path() == scalar.last_path();
        for (int k = 0; k < 3; ++k) {
            same = same && std::memcmp(&a.u(k), &b.u(k), sizeof(float)) == 0 && std::memcmp(&aw.u(k), &bw.u(k), sizeof(float)) == 0;
            same = same && std::memcmp(&a.lambda_lo(k), &b.lambda_lo(k), sizeof(float)) == 0 &&
                   std::memcmp(&a.lambda_hi(k), &b.lambda_hi(k), sizeof(float)) == 0;
        }
        if (!same) {
            if (failed < 5)
                report += format("\n[seed %u] cold: it %d/%d mask %#x/%#x bounds %#x/%#x u %.9g %.9g %.9g / %.9g %.9g %.9g "
                                 "lambda_lo %.9g %.9g %.9g / %.9g %.9g %.9g hi %.9g %.9g %.9g / %.9g %.9g %.9g; warm bounds %#x/%#x u0 %.9g/%.9g",
                                 seed, a.iterations, b.iterations, a.active_mask, b.active_mask, a.bound_mask, b.bound_mask,
                                 a.u(0), a.u(1), a.u(2), b.u(0), b.u(1), b.u(2), a.lambda_lo(0), a.lambda_lo(1),
                                 a.lambda_lo(2), b.lambda_lo(0), b.lambda_lo(1), b.lambda_lo(2), a.lambda_hi(0),
                                 a.lambda_hi(1), a.lambda_hi(2), b.lambda_hi(0), b.lambda_hi(1), b.lambda_hi(2),
                                 aw.bound_mask, bw.bound_mask, aw.u(0), bw.u(0));
            ++failed;
        }
    }
    CHECK_TEXT(failed == 0, (format("%d of %d differ", failed, checked) + report).c_str());
}

TEST(QpDiagonalBox, AWarmStartSurvivesABoundThatGoesAway) {
    // Solve with u_x <= 0.2 active, then drop that bound: the warm start must not keep it.
    std::mt19937 rng(48000000u);
    BoxProblem p = ugv_box(rng, 0, false, false);
    p.rows = 0;
    p.f << -4.0f, 0.0f, 0.0f;  // u_x wants 2
    p.lo.setConstant(-kInf);
    p.hi.setConstant(kInf);
    p.hi(0) = 0.2f;
    DiagonalQp3<kRows> s;
    BoxSolution out;
    CHECK(s.solve(p, out, true) == QpStatus::Optimal);
    CHECK_EQUAL(1u << 3, static_cast<unsigned>(out.bound_mask));
    DOUBLES_EQUAL(0.2, out.u(0), 1e-6);
    DOUBLES_EQUAL(3.6, out.lambda_hi(0), 1e-5);  // H u - f... : 2 (2 - 0.2) = 3.6
    p.hi(0) = kInf;
    CHECK(s.solve(p, out, true) == QpStatus::Optimal);
    CHECK_EQUAL(0u, static_cast<unsigned>(out.bound_mask));
    DOUBLES_EQUAL(2.0, out.u(0), 1e-6);
    // and a plain solve after a box solve does not start from a bound
    QpSolution<3, kRows> plain;
    p.hi(0) = 0.2f;
    CHECK(s.solve(p, out, true) == QpStatus::Optimal);
    CHECK(s.solve(static_cast<const QpProblem<3, kRows>&>(p), plain, true) == QpStatus::Optimal);
    DOUBLES_EQUAL(2.0, plain.u(0), 1e-6);
}

TEST(QpDiagonalBox, BadBoundsGetTheGeneralSolversStatus) {
    std::mt19937 rng(49000000u);
    const BoxProblem base = ugv_box(rng, 8, false, false);
    DiagonalQp3<kRows> s;
    BoxSolution out;
    auto status_with = [&](int k, float lo, float hi) {
        BoxProblem p = base;
        p.lo(k) = lo;
        p.hi(k) = hi;
        const QpStatus st = s.solve(p, out);
        CHECK_TEXT(u_finite(out), "u finite");
        return st;
    };
    const float nan = std::nanf("");
    CHECK(status_with(0, nan, 1.0f) == QpStatus::InvalidInput);
    CHECK(s.last_path() == QpPath::General);
    CHECK(status_with(1, -1.0f, nan) == QpStatus::InvalidInput);
    CHECK(status_with(0, 1.0f, 0.5f) == QpStatus::Infeasible);  // lo > hi
    CHECK(status_with(2, kInf, kInf) == QpStatus::InvalidInput);  // u >= +inf: an infinite row
    CHECK(status_with(1, -kInf, -kInf) == QpStatus::InvalidInput);  // u <= -inf
    // a finite bound beyond float range in v (lo sqrt(h) overflows): the general solver's answer
    CHECK(status_with(2, -3e38f, kInf) == QpStatus::Optimal);
    CHECK(s.last_path() == QpPath::General);
    // rows out of range
    BoxProblem p = base;
    p.rows = kRows + 1;
    CHECK(s.solve(p, out) == QpStatus::InvalidInput);
    // and the next good problem is the special case's again, with H not diagonal the general's
    CHECK(s.solve(base, out) == QpStatus::Optimal);
    CHECK(s.last_path() == QpPath::Diagonal);
    p = base;
    p.H(0, 1) = p.H(1, 0) = 0.5f;
    CHECK(s.solve(p, out) == QpStatus::Optimal);
    CHECK(s.last_path() == QpPath::General);
    const RowForm f = as_rows(p);
    std::string why;
    const RowSolution rows_out = as_rows(out, f, p.rows, why);
    why += check_optimal(f.p, rows_out);
    CHECK_TEXT(why.empty(), why.c_str());
}

TEST(QpDiagonalBox, NoAllocationAcrossBoxSolves) {
    // The special case and its fallback (a NaN bound, lo > hi, H not diagonal), cold and warm.
    std::vector<BoxProblem> problems;
    for (std::uint32_t k = 0; k < 400; ++k) {
        std::mt19937 rng(50000000u + k);
        problems.push_back(k % 2 == 0 ? ugv_box(rng, 8, false, k % 4 == 0) : random_box(50000000u + k));
    }
    problems[3].lo(0) = std::nanf("");
    problems[5].lo(1) = 1.0f, problems[5].hi(1) = 0.0f;
    problems[9].H(0, 1) = problems[9].H(1, 0) = 0.25f;
    DiagonalQp3<kRows> s;
    BoxSolution out;
    int general = 0;
    fleet::test::AllocationWindow window;
    for (std::size_t k = 0; k < problems.size(); ++k) {
        s.solve(problems[k], out, (k & 1) != 0);
        general += s.last_path() == QpPath::General ? 1 : 0;
    }
    LONGS_EQUAL(0, window.allocations());
    CHECK(general >= 3);
}
