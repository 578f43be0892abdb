// README §1 by hand: small traces whose robustness is worked out on paper, for every
// operator, the empty-domain conventions, Gamma and its extension, the sum normalisation and
// the truncated windows at the end of a trace. Both the reference and the engine must give
// exactly these numbers.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "harness.hpp"
#include "ref_eval.hpp"
#include "ref_spec.hpp"

using namespace fleet::monitor;
using namespace fleet::monitor::testing;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One UAV moving along (x[j], y[j]).
Trace uav_path(const std::vector<float>& x, const std::vector<float>& y) {
    Trace t;
    t.count = {1, 0, 0, 0, 0};
    for (std::size_t j = 0; j < x.size(); ++j) {
        TraceSample s;
        s.loc[0].push_back(Loc4{x[j], y[j], 0.0f, 0.0f});
        t.samples.push_back(s);
    }
    return t;
}

// One sample: four signals with sigma 1..4, three UGVs on the x axis at 0, 3, 10, no obstacle.
Trace still_scene() {
    Trace t;
    t.count = {0, 3, 4, 0, 0};
    TraceSample s;
    for (float sigma : {1.0f, 2.0f, 3.0f, 4.0f}) s.loc[2].push_back(Loc4{50.0f, 50.0f, sigma, 0.0f});
    for (float x : {0.0f, 3.0f, 10.0f}) s.loc[1].push_back(Loc4{x, 0.0f, x, 0.0f});
    t.samples.push_back(s);
    return t;
}

// Checks reference and engine (stream and anchored) against `want` for every j.
void expect(const std::string& formula, const Trace& trace, const std::vector<double>& want) {
    const std::string text = "formula p = " + formula;
    const ref::Spec rs = ref::parse(text, trace.period_s);
    const std::vector<double> got_ref = ref::robustness(*rs.formulas[0].f, trace);
    auto spec = std::make_unique<CompiledSpec>();
    std::string err;
    CHECK_TEXT(compile(text, static_cast<float>(trace.period_s), *spec, err), err.c_str());
    const EngineRun run = run_engine(*spec, trace, EvalMode::Stream);
    const EngineRun anchored = run_engine(*spec, trace, EvalMode::Anchored);
    LONGS_EQUAL_TEXT(want.size(), run.stream[0].size(), formula.c_str());
    for (std::size_t j = 0; j < want.size(); ++j) {
        const std::string at = formula + " at j=" + std::to_string(j);
        CHECK_TEXT(agrees(want[j], got_ref[j]), ("reference " + std::to_string(got_ref[j]) + ": " + at).c_str());
        CHECK_TEXT(agrees(want[j], run.stream[0][j]), ("engine " + std::to_string(run.stream[0][j]) + ": " + at).c_str());
    }
    CHECK_TEXT(agrees(want[0], anchored.stream[0].at(0)), ("anchored: " + formula).c_str());
}

}  // namespace

TEST_GROUP(MonitorSemantics){};

TEST(MonitorSemantics, EventuallyAndAlwaysTruncateAtTheEnd) {
    const Trace t = uav_path({1, 5, 2, 8, 3}, {0, 0, 0, 0, 0});
    // sup over [j+1, j+2]; at j = 3 only sample 4 is left, at j = 4 nothing (sup {} = -inf).
    expect("forall u in uav: F[1, 2] u.x >= 4", t, {1, 4, 4, -1, -kInf});
    // inf over [j, j+2], truncated.
    expect("forall u in uav: G[0, 2] u.x >= 4", t, {-3, -2, -2, -1, -1});
    // An empty window of G is inf {} = +inf.
    expect("forall u in uav: G[2, 3] u.x >= 4", t, {-2, -1, -1, kInf, kInf});
    // Nested: F[0,1] of G[0,1].
    expect("forall u in uav: F[0, 1] G[0, 1] u.x >= 4", t, {-2, -2, -1, -1, -1});
}

TEST(MonitorSemantics, UntilIsMaxMinWithClosedPrefix) {
    // rho1 = x, rho2 = y. U[1,2]: sup over j' in [j+1, j+2] of min(y(j'), min x on [j, j']).
    const Trace t = uav_path({3, -1, 4, 4, 4}, {0, 5, 6, -2, 1});
    expect("forall u in uav: u.x >= 0 U[1, 2] u.y >= 0", t, {-1, -1, 1, 1, -kInf});
    // U[0, 0] is min(rho2(j), rho1(j)).
    expect("forall u in uav: u.x >= 0 U[0, 0] u.y >= 0", t, {0, -1, 4, -2, 1});
}

TEST(MonitorSemantics, BooleanConnectives) {
    const Trace t = uav_path({1, 5}, {2, -3});
    expect("forall u in uav: not u.x >= 4", t, {3, -1});
    expect("forall u in uav: u.x >= 4 and u.y >= 0", t, {-3, -3});
    expect("forall u in uav: u.x >= 4 or u.y <= 0", t, {-2, 3});
    expect("true and false", t, {-kInf, -kInf});
    expect("true or false", t, {kInf, kInf});
}

TEST(MonitorSemantics, EmptyDomains) {
    const Trace t = still_scene();  // no obstacle
    expect("forall o in obstacle: o.r >= 100", t, {kInf});
    expect("exists o in obstacle: o.r >= 100", t, {-kInf});
    expect("min o in obstacle: o.r >= 1", t, {kInf});    // min {} = +inf
    expect("min o in obstacle: o.r <= 1", t, {-kInf});   // Algorithm 1's "no agent found" for phi1
    expect("max o in obstacle: o.r >= 1", t, {-kInf});
    expect("sum o in obstacle: o.r >= 1", t, {-kInf});   // undefined: violated either way
    expect("avg o in obstacle: o.r <= 1", t, {-kInf});
    expect("count_sum(1) o in obstacle: true", t, {kInf});   // Gamma(1, {}) = +inf
    expect("count_sum(0) o in obstacle: true", t, {-kInf});  // Gamma(0, .) = -inf
    expect("atleast(1) o in obstacle: true", t, {-kInf});    // at least 1 of nothing
    expect("atleast(0) o in obstacle: true", t, {kInf});
}

TEST(MonitorSemantics, CountingUsesGammaAsPrinted) {
    const Trace t = still_scene();
    // rho of s.sigma >= 2.5 per signal: -1.5, -0.5, 0.5, 1.5.
    expect("forall s in signal: s.sigma >= 2.5", t, {-1.5});
    expect("exists s in signal: s.sigma >= 2.5", t, {1.5});
    expect("count_sum(2) s in signal: s.sigma >= 2.5", t, {-0.5});   // 2nd smallest
    expect("count_sum(2.5) s in signal: s.sigma >= 2.5", t, {0.5});  // ceil 2.5 = 3
    expect("count_sum(5) s in signal: s.sigma >= 2.5", t, {kInf});   // beyond |Z|
    expect("count_avg(0.5) s in signal: s.sigma >= 2.5", t, {-0.5}); // ceil(0.5 * 4) = 2
    expect("count_avg(0.6) s in signal: s.sigma >= 2.5", t, {0.5});  // ceil(2.4) = 3
    expect("count_avg(0.25) s in signal: s.sigma >= 2.5", t, {-1.5});
    expect("atleast(3) s in signal: s.sigma >= 2.5", t, {-0.5});     // 3rd largest
    expect("atleast(2) s in signal: s.sigma >= 2.5", t, {0.5});      // >= 0: two satisfy
    expect("atleast(5) s in signal: s.sigma >= 2.5", t, {-kInf});
}

TEST(MonitorSemantics, AggregationAndTheSumNormalisation) {
    const Trace t = still_scene();  // sigma 1, 2, 3, 4
    expect("sum s in signal: s.sigma >= 4", t, {1.5});    // (10 - 4) / 4
    expect("sum s in signal: s.sigma <= 4", t, {-1.5});   // (4 - 10) / 4
    expect("avg s in signal: s.sigma >= 2", t, {0.5});
    expect("min s in signal: s.sigma <= 3", t, {2});
    expect("max s in signal: s.sigma >= 3", t, {1});
    // The threshold is evaluated outside: per UGV, c = b.tx (0, 3, 10); min over UGVs.
    expect("forall b in ugv: max s in signal: s.sigma >= b.tx", t, {-6});
}

TEST(MonitorSemantics, DomainsDistanceExceptAndBoundary) {
    const Trace t = still_scene();  // UGVs at x = 0, 3, 10 on y = 0
    // Pairwise distance without the pair (i, i): min 3; with it: 0.
    expect("forall i in ugv: forall j in ugv except i: dist(i, j) >= 2", t, {1});
    expect("forall i in ugv: forall j in ugv: dist(i, j) >= 2", t, {-2});
    // Closed annulus: the UGV at exactly 3 m is a member.
    expect("max j in ugv within [0, 3] of (0, 0): j.x >= 0", t, {3});
    expect("max j in ugv within [0, 2.99] of (0, 0): j.x >= 0", t, {0});
    expect("min j in ugv within [1, 20] of (0, 0): j.x >= 0", t, {3});
    // Centre = the current location when `of` is omitted; UGV 10 has no neighbour within 5.
    expect("forall i in ugv: exists j in ugv within [0.5, 5]: true", t, {-kInf});
    expect("count_sum(1) i in ugv: exists j in ugv within [0.5, 5]: true", t, {-kInf});
    expect("atleast(2) i in ugv: exists j in ugv within [0.5, 5]: true", t, {kInf});
    // Type sets: signals and UGVs together, negation.
    expect("count_sum(1) v in signal | ugv: v.x >= 0", t, {0});
    expect("forall v in !(uav | target | obstacle): v.y >= 0", t, {0});
}
