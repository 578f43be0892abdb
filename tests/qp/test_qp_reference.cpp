// The double-precision QP reference (qp_reference.hpp) checked on its own, without the
// firmware solver: hand-solved problems, its own KKT residuals on the random instances the
// solver tests use, agreement with a second independent method (Hildreth's dual coordinate
// ascent) on well-conditioned instances, and what the instance generator covers.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "qp_instances.hpp"
#include "qp_reference.hpp"

// CppUTest last: its new/malloc macros must not reach the standard headers.
#include "CppUTest/TestHarness.h"

namespace {

namespace ref = fleet::test::qp_reference;
using namespace fleet::test::qp_instances;

constexpr double kRefKktTol = 1e-9;

ref::Problem make(int n, int m, std::initializer_list<double> H, std::initializer_list<double> f,
                  std::initializer_list<double> A, std::initializer_list<double> b) {
    ref::Problem p(n, m);
    p.H.assign(H);
    p.f.assign(f);
    p.A.assign(A);
    p.b.assign(b);
    return p;
}

/// Hildreth's method: coordinate ascent on the dual, lambda_i <- max(0, lambda_i +
/// (b_i - a_i'u) / (a_i'H^-1 a_i)), u = H^-1 (A'lambda - f). Independent of the enumeration.
std::vector<double> hildreth(const ref::Problem& p, int sweeps, bool& converged) {
    const int n = p.n, m = p.m;
    // H^-1 column by column
    std::vector<double> Hinv(static_cast<std::size_t>(n * n));
    for (int c = 0; c < n; ++c) {
        ref::Problem e(n, 0);
        e.H = p.H;
        for (int j = 0; j < n; ++j) e.f[static_cast<std::size_t>(j)] = j == c ? -1.0 : 0.0;
        const std::vector<double> col = ref::unconstrained_minimiser(e);  // H^-1 e_c
        for (int j = 0; j < n; ++j) Hinv[static_cast<std::size_t>(j * n + c)] = col[static_cast<std::size_t>(j)];
    }
    std::vector<double> u = ref::unconstrained_minimiser(p), lambda(static_cast<std::size_t>(m), 0.0);
    std::vector<double> hia(static_cast<std::size_t>(m * n));  // H^-1 a_i
    std::vector<double> d(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) {
        double aha = 0.0;
        for (int j = 0; j < n; ++j) {
            double v = 0.0;
            for (int k = 0; k < n; ++k) v += Hinv[static_cast<std::size_t>(j * n + k)] * p.a(i, k);
            hia[static_cast<std::size_t>(i * n + j)] = v;
            aha += p.a(i, j) * v;
        }
        d[static_cast<std::size_t>(i)] = aha;
    }
    converged = false;
    for (int s = 0; s < sweeps; ++s) {
        double change = 0.0;
        for (int i = 0; i < m; ++i) {
            if (!(d[static_cast<std::size_t>(i)] > 0.0)) continue;  // zero row
            double au = 0.0;
            for (int j = 0; j < n; ++j) au += p.a(i, j) * u[static_cast<std::size_t>(j)];
            const double old = lambda[static_cast<std::size_t>(i)];
            const double nw = std::max(0.0, old + (p.b[static_cast<std::size_t>(i)] - au) / d[static_cast<std::size_t>(i)]);
            const double delta = nw - old;
            if (delta != 0.0) {
                lambda[static_cast<std::size_t>(i)] = nw;
                for (int j = 0; j < n; ++j) u[static_cast<std::size_t>(j)] += delta * hia[static_cast<std::size_t>(i * n + j)];
                change = std::max(change, std::fabs(delta) * std::sqrt(d[static_cast<std::size_t>(i)]));
            }
        }
        if (change < 1e-13) {
            converged = true;
            break;
        }
    }
    return u;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
    return d;
}
double max_abs(const std::vector<double>& a) {
    double d = 0.0;
    for (double v : a) d = std::max(d, std::fabs(v));
    return d;
}

struct Log {
    int checked = 0;
    int hildreth_tried = 0;      // well-conditioned feasible instances with rows
    int hildreth_converged = 0;  // ... on which Hildreth's method converged (and was compared)
    int failed = 0;
    std::string report;
    void record(const std::string& what, const std::string& why) {
        ++checked;
        if (why.empty()) return;
        if (failed < 5) report += format("\n[%d] ", failed + 1) + what + why;
        ++failed;
    }
    std::string summary(const char* label) const {
        return format("%s: %d of %d instances failed (first 5 below)", label, failed, checked) + report;
    }
};

template <int N, int M>
void reference_self_check(std::uint32_t first_seed, int count, Log& log) {
    for (int k = 0; k < count; ++k) {
        const Instance<N, M> inst = make_instance<N, M>(first_seed + static_cast<std::uint32_t>(k));
        const ref::Problem rp = to_reference(inst.p);
        const ref::Solution s = ref::solve_by_enumeration(rp);
        std::string why;
        const bool expect_infeasible = inst.kind == Kind::Infeasible;
        if (expect_infeasible != (s.status == ref::Status::Infeasible) || s.status == ref::Status::NotConvex) {
            why += format("\n  reference status %d, instance built %s", static_cast<int>(s.status), kind_name(inst.kind));
        }
        if (s.status == ref::Status::Optimal) {
            const ref::Residuals r = ref::kkt_residuals(rp, s.u.data(), s.lambda.data());
            if (!(r.max() <= kRefKktTol)) {
                why += format("\n  reference KKT residuals stat %.3g primal %.3g dual %.3g compl %.3g", r.stationarity,
                              r.primal, r.dual, r.complementarity);
            }
            if (inst.cond <= 100.0 && rp.m > 0) {
                bool converged = false;
                const std::vector<double> uh = hildreth(rp, 20000, converged);
                const double err = max_abs_diff(uh, s.u) / (1.0 + max_abs(s.u));
                ++log.hildreth_tried;
                log.hildreth_converged += converged ? 1 : 0;
                if (converged && !(err <= 1e-6)) {
                    why += format("\n  Hildreth disagrees: %.3g scaled; u_ref=", err) +
                           ref::describe_vector(s.u.data(), N) + " u_hildreth=" + ref::describe_vector(uh.data(), N);
                }
            }
        }
        log.record(inst.describe(), why);
    }
}

}  // namespace

TEST_GROUP(QpReferenceKnown){};

TEST(QpReferenceKnown, OneDimensionalBounds) {
    // min 1/2 u^2 - 3u: unconstrained u = 3
    ref::Solution s = ref::solve_by_enumeration(make(1, 1, {1}, {-3}, {1}, {5}));  // u >= 5
    CHECK(s.status == ref::Status::Optimal);
    DOUBLES_EQUAL(5.0, s.u[0], 1e-12);
    DOUBLES_EQUAL(2.0, s.lambda[0], 1e-12);
    s = ref::solve_by_enumeration(make(1, 1, {1}, {-3}, {-1}, {-1}));  // u <= 1
    DOUBLES_EQUAL(1.0, s.u[0], 1e-12);
    DOUBLES_EQUAL(2.0, s.lambda[0], 1e-12);
    s = ref::solve_by_enumeration(make(1, 1, {1}, {-3}, {1}, {0}));  // u >= 0 inactive
    DOUBLES_EQUAL(3.0, s.u[0], 1e-12);
    DOUBLES_EQUAL(0.0, s.lambda[0], 1e-12);
    LONGS_EQUAL(0, s.active_set);
}

TEST(QpReferenceKnown, BoxProjection) {
    // H = I, unconstrained optimum (3, -4), box |u_i| <= 1 -> (1, -1), lambda = (2, 3) on the upper/lower rows
    const ref::Solution s = ref::solve_by_enumeration(
        make(2, 4, {1, 0, 0, 1}, {-3, 4}, {1, 0, -1, 0, 0, 1, 0, -1}, {-1, -1, -1, -1}));
    CHECK(s.status == ref::Status::Optimal);
    DOUBLES_EQUAL(1.0, s.u[0], 1e-12);
    DOUBLES_EQUAL(-1.0, s.u[1], 1e-12);
    DOUBLES_EQUAL(2.0, s.lambda[1], 1e-12);
    DOUBLES_EQUAL(3.0, s.lambda[2], 1e-12);
}

TEST(QpReferenceKnown, DegenerateVertexAndDuplicates) {
    // five lines through (1, 1), duplicated and scaled rows; min |u|^2 -> (1, 1)
    const ref::Problem p = make(2, 7, {2, 0, 0, 2}, {0, 0}, {1, 0, 0, 1, 1, 1, 1, 2, 2, 1, 2, 0, 1, 0},
                                {1, 1, 2, 3, 3, 2, 1});
    const ref::Solution s = ref::solve_by_enumeration(p);
    CHECK(s.status == ref::Status::Optimal);
    DOUBLES_EQUAL(1.0, s.u[0], 1e-12);
    DOUBLES_EQUAL(1.0, s.u[1], 1e-12);
    CHECK(ref::kkt_residuals(p, s.u.data(), s.lambda.data()).max() < 1e-12);
    CHECK(s.candidates > 1);  // several multiplier choices, one u
}

TEST(QpReferenceKnown, InfeasibleAndZeroRows) {
    CHECK(ref::solve_by_enumeration(make(1, 2, {1}, {0}, {1, -1}, {1, 0})).status == ref::Status::Infeasible);
    CHECK(ref::solve_by_enumeration(make(2, 1, {1, 0, 0, 1}, {0, 0}, {0, 0}, {1})).status == ref::Status::Infeasible);
    const ref::Solution s = ref::solve_by_enumeration(make(2, 2, {1, 0, 0, 1}, {-1, -2}, {0, 0, 0, 0}, {0, -1}));
    CHECK(s.status == ref::Status::Optimal);
    DOUBLES_EQUAL(1.0, s.u[0], 1e-12);
    DOUBLES_EQUAL(2.0, s.u[1], 1e-12);
    // empty triangle: x >= 1, y >= 1, x + y <= 1
    CHECK(ref::solve_by_enumeration(make(2, 3, {1, 0, 0, 1}, {0, 0}, {1, 0, 0, 1, -1, -1}, {1, 1, -1})).status ==
          ref::Status::Infeasible);
}

TEST(QpReferenceKnown, NotPositiveDefinite) {
    CHECK(ref::solve_by_enumeration(make(2, 0, {1, 0, 0, -1}, {0, 0}, {}, {})).status == ref::Status::NotConvex);
    CHECK(ref::solve_by_enumeration(make(2, 0, {1, 0, 0, 0}, {0, 0}, {}, {})).status == ref::Status::NotConvex);
}

TEST(QpReferenceKnown, ResidualsAreScaled) {
    // the exact optimum of a 1-D problem, and the same problem scaled by 1e6: same residuals
    const ref::Problem p = make(1, 1, {1}, {-3}, {1}, {5});
    const double u = 5.0 * (1.0 + 1e-7), l = 2.0;
    const ref::Residuals r1 = ref::kkt_residuals(p, &u, &l);
    const ref::Problem q = make(1, 1, {1e6}, {-3e6}, {1}, {5});
    const double lq = 2e6;
    const ref::Residuals r2 = ref::kkt_residuals(q, &u, &lq);
    CHECK(r1.stationarity > 0.0 && r1.stationarity < 1e-6);
    DOUBLES_EQUAL(r1.stationarity, r2.stationarity, 1e-7);
    DOUBLES_EQUAL(0.0, r1.primal, 0.0);
    const double bad = 4.0;  // violates u >= 5 by 1
    CHECK(ref::kkt_residuals(p, &bad, &l).primal > 0.05);
}

TEST_GROUP(QpReferenceRandom){};

TEST(QpReferenceRandom, KktAndSecondMethodOnGeneratedInstances) {
    Log log;
    reference_self_check<1, 4>(101000u, 200, log);
    reference_self_check<2, 10>(102000u, 200, log);
    reference_self_check<3, 8>(103000u, 200, log);
    reference_self_check<3, 20>(104000u, 100, log);
    reference_self_check<4, 12>(105000u, 100, log);
    CHECK_TEXT(log.failed == 0, log.summary("reference self-check").c_str());
    // the second method must actually have been compared on most well-conditioned instances
    CHECK_TEXT(log.hildreth_tried >= 200 && log.hildreth_converged >= log.hildreth_tried * 3 / 4,
               format("Hildreth converged on %d of %d", log.hildreth_converged, log.hildreth_tried).c_str());
}

TEST(QpReferenceRandom, GeneratorCoversTheCases) {
    int feasible = 0, infeasible = 0, several_active = 0, more_active_than_n = 0, no_rows = 0, unconstrained = 0;
    int ill_conditioned = 0, dependent_rows_active = 0, total = 0;
    auto tally = [&](const auto& inst) {
        const ref::Problem rp = to_reference(inst.p);
        const ref::Solution s = ref::solve_by_enumeration(rp);
        const int n = rp.n;
        ++total;
        if (rp.m == 0) ++no_rows;
        if (inst.cond > 1e3) ++ill_conditioned;
        if (s.status == ref::Status::Infeasible) ++infeasible;
        if (s.status != ref::Status::Optimal) return;
        ++feasible;
        int active = 0;
        for (int i = 0; i < rp.m; ++i) {
            double ax = 0.0, sc = 1.0 + std::fabs(rp.b[static_cast<std::size_t>(i)]);
            for (int j = 0; j < n; ++j) {
                ax += rp.a(i, j) * s.u[static_cast<std::size_t>(j)];
                sc += std::fabs(rp.a(i, j) * s.u[static_cast<std::size_t>(j)]);
            }
            if (std::fabs(ax - rp.b[static_cast<std::size_t>(i)]) <= 1e-7 * sc) ++active;
        }
        if (active == 0) ++unconstrained;
        if (active >= 2) ++several_active;
        if (active > n) ++more_active_than_n;
        if (active > __builtin_popcount(s.active_set)) ++dependent_rows_active;
    };
    for (std::uint32_t k = 0; k < 300; ++k) tally(make_instance<2, 10>(202000u + k));
    for (std::uint32_t k = 0; k < 300; ++k) tally(make_instance<3, 8>(203000u + k));
    const std::string counts = format(
        "total %d: feasible %d, infeasible %d, >=2 active %d, >n active %d, active rows beyond the basis %d, "
        "unconstrained optimum %d, no rows %d, cond>1e3 %d",
        total, feasible, infeasible, several_active, more_active_than_n, dependent_rows_active, unconstrained, no_rows,
        ill_conditioned);
    CHECK_TEXT(feasible >= total * 8 / 10, counts.c_str());
    CHECK_TEXT(infeasible >= total / 20, counts.c_str());
    CHECK_TEXT(several_active >= feasible / 4, counts.c_str());
    CHECK_TEXT(more_active_than_n >= 10, counts.c_str());
    CHECK_TEXT(unconstrained >= 10, counts.c_str());
    CHECK_TEXT(no_rows >= 20, counts.c_str());
    CHECK_TEXT(ill_conditioned >= 60, counts.c_str());
}
