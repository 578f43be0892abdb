// The UGV-shaped QP (the planner's per-step problem): N = 3, u = (u_x, u_y, delta),
//
//     minimise   |u_xy - u_nom|^2 + 100 delta^2    H = diag(2, 2, 200), f = (-2 u_nom, 0)
//     rows       0      CBF           g'u_xy + delta >= -gamma h      (1 in the delta column)
//                1..4   velocity box  -umax <= u_x, u_y <= umax
//                5      delta >= 0
//                6..9   rate box      u_prev - du <= u_x, u_y <= u_prev + du
//                10..17 inter-vehicle g_j'u_xy >= -gamma h_j            (0 in the delta column; optional)
//
// With the quadratic slack weight the CBF row, when binding, is met by moving u_xy along g
// and by a small delta together: u_xy = u_nom + (lambda / 2) g, delta = lambda / 200, with
// lambda = v / (|g|^2 / 2 + 1 / 200) for a violation v = c - g'u_nom (c = -gamma h). delta is
// then a 1 / (1 + 100 |g|^2) share of the violation; it becomes large only when the box keeps
// u_xy from reaching the row. With an additional linear slack weight rho (f_delta = rho >
// lambda) delta is exactly 0 until the CBF row conflicts with the box.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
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

constexpr int kUgvM = 18;
using UgvProblem = QpProblem<3, kUgvM>;
using UgvSolution = QpSolution<3, kUgvM>;

struct UgvCase {
    float unom[2] = {0, 0};
    float g[2] = {1, 0};
    float c = -1.0f;  ///< -gamma h
    float umax = 1.0f;
    float uprev[2] = {0, 0};
    float du = 0.5f;
    float rho = 0.0f;  ///< linear slack weight f_delta
    int inter = 0;     ///< inter-vehicle rows in use (0..8)
    float ig[8][2] = {};
    float ic[8] = {};

    std::string describe() const {
        std::string s = format("u_nom=(%.9g, %.9g) g=(%.9g, %.9g) c=%.9g umax=%.9g u_prev=(%.9g, %.9g) du=%.9g rho=%.9g",
                               static_cast<double>(unom[0]), static_cast<double>(unom[1]), static_cast<double>(g[0]),
                               static_cast<double>(g[1]), static_cast<double>(c), static_cast<double>(umax),
                               static_cast<double>(uprev[0]), static_cast<double>(uprev[1]), static_cast<double>(du),
                               static_cast<double>(rho));
        for (int j = 0; j < inter; ++j) {
            s += format(" inter%d=(%.9g, %.9g | %.9g)", j, static_cast<double>(ig[j][0]), static_cast<double>(ig[j][1]),
                        static_cast<double>(ic[j]));
        }
        return s;
    }
    /// The box u_xy lives in: velocity box intersected with the rate box.
    float lo(int k) const { return std::max(-umax, uprev[k] - du); }
    float hi(int k) const { return std::min(umax, uprev[k] + du); }
};

UgvProblem build(const UgvCase& c) {
    UgvProblem p;
    p.H.setZero();
    p.H(0, 0) = 2.0f;
    p.H(1, 1) = 2.0f;
    p.H(2, 2) = 200.0f;
    p.f << -2.0f * c.unom[0], -2.0f * c.unom[1], c.rho;
    p.A.setZero();
    p.b.setZero();
    p.A.row(0) << c.g[0], c.g[1], 1.0f;
    p.b(0) = c.c;
    p.A(1, 0) = 1.0f;
    p.b(1) = -c.umax;
    p.A(2, 0) = -1.0f;
    p.b(2) = -c.umax;
    p.A(3, 1) = 1.0f;
    p.b(3) = -c.umax;
    p.A(4, 1) = -1.0f;
    p.b(4) = -c.umax;
    p.A(5, 2) = 1.0f;
    p.b(5) = 0.0f;
    p.A(6, 0) = 1.0f;
    p.b(6) = c.uprev[0] - c.du;
    p.A(7, 0) = -1.0f;
    p.b(7) = -(c.uprev[0] + c.du);
    p.A(8, 1) = 1.0f;
    p.b(8) = c.uprev[1] - c.du;
    p.A(9, 1) = -1.0f;
    p.b(9) = -(c.uprev[1] + c.du);
    for (int j = 0; j < c.inter; ++j) {
        p.A(10 + j, 0) = c.ig[j][0];
        p.A(10 + j, 1) = c.ig[j][1];
        p.b(10 + j) = c.ic[j];
    }
    p.rows = 10 + c.inter;
    return p;
}

/// A random case: umax in [0.5, 2], u_prev in the velocity box, du in [0.1, 1], u_nom in
/// [-3, 3]^2, g a random direction of length [0.2, 2].
UgvCase random_case(std::mt19937& rng) {
    UgvCase c;
    c.umax = static_cast<float>(uniform(rng, 0.5, 2.0));
    c.du = static_cast<float>(uniform(rng, 0.1, 1.0));
    for (int k = 0; k < 2; ++k) {
        c.uprev[k] = static_cast<float>(uniform(rng, -c.umax, c.umax));
        c.unom[k] = static_cast<float>(uniform(rng, -3.0, 3.0));
    }
    const double ang = uniform(rng, 0.0, 6.283185307179586), len = uniform(rng, 0.2, 2.0);
    c.g[0] = static_cast<float>(len * std::cos(ang));
    c.g[1] = static_cast<float>(len * std::sin(ang));
    return c;
}

double dot_g(const UgvCase& c, double x, double y) {
    return static_cast<double>(c.g[0]) * x + static_cast<double>(c.g[1]) * y;
}

/// max of g'u_xy over the box
double box_max_g(const UgvCase& c) {
    double m = 0.0;
    for (int k = 0; k < 2; ++k) m += static_cast<double>(c.g[k]) * static_cast<double>(c.g[k] >= 0 ? c.hi(k) : c.lo(k));
    return m;
}

/// The CBF multiplier with delta held at 0 and the row reachable inside the box: u_xy =
/// clip(u_nom + lambda g / 2) (H = 2 I on u_xy, separable box), lambda solving
/// g'clip(u_nom + lambda g / 2) = c, found by bisection in double.
double cbf_multiplier_without_delta(const UgvCase& c) {
    auto phi = [&c](double lambda) {
        double s = 0.0;
        for (int k = 0; k < 2; ++k) {
            const double uk = std::min(std::max(static_cast<double>(c.unom[k]) + lambda / 2.0 * static_cast<double>(c.g[k]),
                                                static_cast<double>(c.lo(k))),
                                       static_cast<double>(c.hi(k)));
            s += static_cast<double>(c.g[k]) * uk;
        }
        return s;
    };
    if (phi(0.0) >= static_cast<double>(c.c)) return 0.0;
    double lo = 0.0, hi = 1.0;
    while (phi(hi) < static_cast<double>(c.c) && hi < 1e12) hi *= 2.0;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (phi(mid) < static_cast<double>(c.c) ? lo : hi) = mid;
    }
    return hi;
}

struct Log {
    int checked = 0, failed = 0;
    std::string report;
    void record(std::uint32_t seed, const UgvCase& c, const std::string& why) {
        ++checked;
        if (why.empty()) return;
        if (failed < 5) report += format("\n[seed %u] ", seed) + c.describe() + why;
        ++failed;
    }
    std::string summary(const char* what) const {
        return format("%s: %d of %d cases failed", what, failed, checked) + report;
    }
};

UgvSolution solve_both(const UgvProblem& p, std::string& why) {
    fleet::test::TestedQp<3, kUgvM> solver;
    UgvSolution s, w;
    solver.solve(p, s, false);
    why += check_optimal(p, s);
    // and warm from a different UGV problem
    UgvProblem q = p;
    q.f(0) = -q.f(0);
    fleet::test::TestedQp<3, kUgvM> warm;
    warm.solve(q, w, true);
    warm.solve(p, w, true);
    const std::string ww = check_optimal(p, w);
    if (!ww.empty()) why += "\n  (warm)" + ww;
    return s;
}

}  // namespace

TEST_GROUP(QpUgv){};

TEST(QpUgv, NonBindingCbfGivesTheBoxClippedNominal) {
    Log log;
    int clipped = 0;
    for (std::uint32_t seed = 20000; seed < 20500; ++seed) {
        std::mt19937 rng(seed);
        UgvCase c = random_case(rng);
        double clip[2];
        for (int k = 0; k < 2; ++k) {
            clip[k] = std::min(std::max(static_cast<double>(c.unom[k]), static_cast<double>(c.lo(k))),
                               static_cast<double>(c.hi(k)));
        }
        if (clip[0] != c.unom[0] || clip[1] != c.unom[1]) ++clipped;
        c.c = static_cast<float>(dot_g(c, clip[0], clip[1]) - uniform(rng, 0.05, 2.0));  // slack at the clipped nominal
        std::string why;
        const UgvSolution s = solve_both(build(c), why);
        const double ex = std::fabs(static_cast<double>(s.u(0)) - clip[0]);
        const double ey = std::fabs(static_cast<double>(s.u(1)) - clip[1]);
        if (!(ex <= 1e-6 * (1 + std::fabs(clip[0])) && ey <= 1e-6 * (1 + std::fabs(clip[1])))) {
            why += format("\n  u_xy = (%.9g, %.9g), clipped nominal (%.9g, %.9g)", static_cast<double>(s.u(0)),
                          static_cast<double>(s.u(1)), clip[0], clip[1]);
        }
        if (!(std::fabs(s.u(2)) <= 1e-7f)) why += format("\n  delta = %.9g, expected 0", static_cast<double>(s.u(2)));
        if ((s.active_mask & 1u) != 0 && s.lambda(0) != 0.0f) why += "\n  CBF row active";
        log.record(seed, c, why);
    }
    CHECK_TEXT(log.failed == 0, log.summary("non-binding CBF").c_str());
    CHECK(clipped > 200);  // most cases do saturate
}

TEST(QpUgv, BindingCbfInsideTheBoxMovesAlongG) {
    // u_nom well inside the box, violation v small enough that u_nom + (lambda/2) g stays inside
    Log log;
    for (std::uint32_t seed = 21000; seed < 21500; ++seed) {
        std::mt19937 rng(seed);
        UgvCase c = random_case(rng);
        c.umax = 2.0f;
        c.du = 1.0f;
        for (int k = 0; k < 2; ++k) {
            c.uprev[k] = static_cast<float>(uniform(rng, -0.5, 0.5));
            c.unom[k] = c.uprev[k] + static_cast<float>(uniform(rng, -0.3, 0.3));
        }
        const double gg = dot_g(c, c.g[0], c.g[1]);
        const double g_norm = std::sqrt(gg);
        // the step (lambda/2)|g| = v / (|g| (1 + 1/(100 |g|^2))) must stay below 0.3 (box margin >= 0.4)
        const double v = uniform(rng, 0.02, 0.3) * g_norm;
        c.c = static_cast<float>(dot_g(c, c.unom[0], c.unom[1]) + v);
        const double vv = static_cast<double>(c.c) - dot_g(c, c.unom[0], c.unom[1]);  // after rounding
        const double lambda = vv / (gg / 2.0 + 1.0 / 200.0);
        const double ux = static_cast<double>(c.unom[0]) + lambda / 2.0 * static_cast<double>(c.g[0]);
        const double uy = static_cast<double>(c.unom[1]) + lambda / 2.0 * static_cast<double>(c.g[1]);
        const double delta = lambda / 200.0;
        std::string why;
        const UgvSolution s = solve_both(build(c), why);
        const double sx = static_cast<double>(s.u(0)), sy = static_cast<double>(s.u(1)), sd = static_cast<double>(s.u(2));
        // on the CBF row
        const double row = dot_g(c, sx, sy) + sd - static_cast<double>(c.c);
        if (!(std::fabs(row) <= 1e-5 * (1.0 + std::fabs(static_cast<double>(c.c)) + g_norm * 3.0))) {
            why += format("\n  g'u + delta - c = %.3g: not on the CBF row", row);
        }
        // minimal deviation: u_xy - u_nom parallel to g, and the closed form
        const double dx = sx - static_cast<double>(c.unom[0]), dy = sy - static_cast<double>(c.unom[1]);
        const double cross = (dx * static_cast<double>(c.g[1]) - dy * static_cast<double>(c.g[0])) / g_norm;
        if (!(std::fabs(cross) <= 1e-5)) why += format("\n  deviation has a component %.3g across g", cross);
        if (!(std::fabs(sx - ux) <= 1e-5 && std::fabs(sy - uy) <= 1e-5 && std::fabs(sd - delta) <= 1e-6)) {
            why += format("\n  u = (%.9g, %.9g, %.9g), closed form (%.9g, %.9g, %.9g)", sx, sy, sd, ux, uy, delta);
        }
        // delta is the small share 1 / (1 + 100 |g|^2) of the violation
        if (!(sd > 0.0 && sd <= vv / (1.0 + 100.0 * gg) * (1.0 + 1e-3) + 1e-7)) {
            why += format("\n  delta %.9g, expected about %.9g of the violation %.9g", sd, vv / (1.0 + 100.0 * gg), vv);
        }
        if ((s.active_mask & 1u) == 0 || !(s.lambda(0) > 0.0f)) why += "\n  CBF row not active with a positive multiplier";
        log.record(seed, c, why);
    }
    CHECK_TEXT(log.failed == 0, log.summary("binding CBF inside the box").c_str());
}

TEST(QpUgv, LinearSlackWeightKeepsDeltaZeroUntilTheBoxConflicts) {
    // f_delta = rho = 20: delta = 0 while the CBF multiplier of the delta-free problem is below
    // rho (row reachable inside the box at that price); delta > 0 when c exceeds max over the
    // box of g'u_xy.
    Log log;
    int conflicts = 0, reachable = 0;
    for (std::uint32_t seed = 22000; seed < 22500; ++seed) {
        std::mt19937 rng(seed);
        UgvCase c = random_case(rng);
        c.rho = 20.0f;
        const bool conflict = chance(rng, 0.5);
        const double bmax = box_max_g(c);
        const double cur = dot_g(c, std::min(std::max(static_cast<double>(c.unom[0]), static_cast<double>(c.lo(0))), static_cast<double>(c.hi(0))),
                                 std::min(std::max(static_cast<double>(c.unom[1]), static_cast<double>(c.lo(1))), static_cast<double>(c.hi(1))));
        // conflict: c beyond what the box allows; else between the clipped nominal and the box maximum
        c.c = static_cast<float>(conflict ? bmax + uniform(rng, 0.01, 0.5) : cur + (bmax - cur) * uniform(rng, 0.1, 0.9));
        std::string why;
        const UgvSolution s = solve_both(build(c), why);
        const double sd = static_cast<double>(s.u(2));
        if (conflict) {
            ++conflicts;
            const double need = static_cast<double>(c.c) - bmax;  // delta can be no smaller
            if (!(sd > 0.0 && sd >= need - 1e-5 * (1.0 + std::fabs(static_cast<double>(c.c))))) {
                why += format("\n  conflict: delta %.9g, at least %.9g needed", sd, need);
            }
        } else {
            const double lambda = cbf_multiplier_without_delta(c);
            if (lambda < 0.9 * static_cast<double>(c.rho)) {
                ++reachable;
                if (!(std::fabs(sd) <= 1e-6)) {
                    why += format("\n  reachable CBF row (multiplier %.3g < rho): delta %.9g, expected 0", lambda, sd);
                }
            }
        }
        log.record(seed, c, why);
    }
    CHECK_TEXT(log.failed == 0, log.summary("linear slack weight").c_str());
    CHECK(conflicts > 150 && reachable > 150);
}

TEST(QpUgv, BindingCbfConflictingWithTheBoxUsesDelta) {
    // quadratic slack only: c beyond the box maximum of g'u_xy; the solution matches the
    // enumeration (check_optimal), delta >= c - max_box g'u_xy > 0, u_xy stays in the box.
    Log log;
    for (std::uint32_t seed = 23000; seed < 23500; ++seed) {
        std::mt19937 rng(seed);
        UgvCase c = random_case(rng);
        const double bmax = box_max_g(c);
        c.c = static_cast<float>(bmax + uniform(rng, 0.01, 1.0));
        std::string why;
        const UgvSolution s = solve_both(build(c), why);
        const double sd = static_cast<double>(s.u(2));
        const double need = static_cast<double>(c.c) - bmax;
        if (!(sd > 0.0 && sd >= need - 1e-5 * (1.0 + std::fabs(static_cast<double>(c.c))))) {
            why += format("\n  delta %.9g, at least %.9g needed", sd, need);
        }
        for (int k = 0; k < 2; ++k) {
            const float uk = s.u(k);
            if (!(uk >= c.lo(k) - 1e-5f && uk <= c.hi(k) + 1e-5f)) {
                why += format("\n  u[%d] = %.9g outside [%.9g, %.9g]", k, static_cast<double>(uk),
                              static_cast<double>(c.lo(k)), static_cast<double>(c.hi(k)));
            }
        }
        log.record(seed, c, why);
    }
    CHECK_TEXT(log.failed == 0, log.summary("CBF conflicting with the box").c_str());
}

TEST(QpUgv, InterVehicleRowsAgainstTheReference) {
    // 8 hard inter-vehicle rows g_j'u_xy >= c_j with c_j <= 0 (each neighbour's barrier
    // h_j >= 0, so u_xy = 0 is feasible when the rate box holds 0), plus a CBF row of any kind
    Log log;
    int active_inter = 0;
    for (std::uint32_t seed = 24000; seed < 24400; ++seed) {
        std::mt19937 rng(seed);
        UgvCase c = random_case(rng);
        c.du = static_cast<float>(uniform(rng, 0.3, 1.0));
        for (int k = 0; k < 2; ++k) c.uprev[k] = static_cast<float>(uniform(rng, -0.25, 0.25));
        c.c = static_cast<float>(dot_g(c, c.unom[0], c.unom[1]) + uniform(rng, -1.0, 1.0));
        c.inter = 8;
        for (int j = 0; j < 8; ++j) {
            const double ang = uniform(rng, 0.0, 6.283185307179586);
            const double len = uniform(rng, 0.5, 3.0);
            c.ig[j][0] = static_cast<float>(len * std::cos(ang));
            c.ig[j][1] = static_cast<float>(len * std::sin(ang));
            c.ic[j] = static_cast<float>(-uniform(rng, 0.0, 2.0));
        }
        std::string why;
        const UgvProblem p = build(c);
        const UgvSolution s = solve_both(p, why);
        for (int j = 0; j < 8; ++j) {
            const double slack = static_cast<double>(c.ig[j][0]) * static_cast<double>(s.u(0)) +
                                 static_cast<double>(c.ig[j][1]) * static_cast<double>(s.u(1)) - static_cast<double>(c.ic[j]);
            if (slack < -1e-5) why += format("\n  inter-vehicle row %d violated by %.3g", j, -slack);
        }
        if (!(s.u(2) >= -1e-7f)) why += format("\n  delta %.9g < 0", static_cast<double>(s.u(2)));
        if ((s.active_mask >> 10) != 0) ++active_inter;
        log.record(seed, c, why);
    }
    CHECK_TEXT(log.failed == 0, log.summary("inter-vehicle rows").c_str());
    CHECK(active_inter > 50);
}

TEST(QpUgv, WarmStartAlongASmoothTrajectory) {
    // 1000 control steps: u_nom turning, an obstacle's CBF row sweeping past, the rate box
    // following the previous command, four neighbours drifting; warm and cold agree and warm
    // needs no more iterations in total
    fleet::test::TestedQp<3, kUgvM> warm_solver;
    UgvSolution warm, cold;
    long it_warm = 0, it_cold = 0;
    int failed = 0, changes = 0;
    std::uint32_t last = 0;
    std::string report;
    float uprev[2] = {0.0f, 0.0f};
    for (int k = 0; k < 1000; ++k) {
        const double t = 0.02 * k;
        UgvCase c;
        c.umax = 1.5f;
        c.du = 0.15f;
        c.uprev[0] = uprev[0];
        c.uprev[1] = uprev[1];
        c.unom[0] = static_cast<float>(2.0 * std::cos(0.5 * t));
        c.unom[1] = static_cast<float>(2.0 * std::sin(0.35 * t));
        c.g[0] = static_cast<float>(std::cos(0.8 * t + 1.0));
        c.g[1] = static_cast<float>(std::sin(0.8 * t + 1.0));
        c.c = static_cast<float>(-0.5 + 1.2 * std::sin(0.3 * t));
        c.inter = 4;
        for (int j = 0; j < 4; ++j) {
            c.ig[j][0] = static_cast<float>(std::cos(0.2 * t + 1.57 * j));
            c.ig[j][1] = static_cast<float>(std::sin(0.2 * t + 1.57 * j));
            c.ic[j] = static_cast<float>(-0.6 - 0.5 * std::sin(0.4 * t + j));
        }
        const UgvProblem p = build(c);
        warm_solver.solve(p, warm, true);
        fleet::test::TestedQp<3, kUgvM> cold_solver;
        cold_solver.solve(p, cold, false);
        it_warm += warm.iterations;
        it_cold += cold.iterations;
        if (k > 0 && cold.active_mask != last) ++changes;
        last = cold.active_mask;
        std::string why = check_optimal(p, warm);
        const double d = scaled_distance(warm, u_of(cold));
        if (!(d <= kUTol)) why += format("\n  warm/cold differ by %.3g; cold ", d) + describe_solution(cold);
        if (!why.empty()) {
            if (failed < 5) report += format("\n[step %d] ", k) + c.describe() + why;
            ++failed;
        }
        uprev[0] = warm.u(0);
        uprev[1] = warm.u(1);
    }
    const std::string summary =
        format("UGV trajectory: %d of 1000 steps failed; iterations warm %ld, cold %ld; %d active-set changes", failed,
               it_warm, it_cold, changes);
    CHECK_TEXT(failed == 0, (summary + report).c_str());
    CHECK_TEXT(it_warm <= it_cold, summary.c_str());
    CHECK_TEXT(changes >= 10, summary.c_str());
}
