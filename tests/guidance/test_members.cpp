// Engine::members() and member_location() (firmware/monitor/engine.hpp): per-member values of
// a formula's outermost binder, against values computed here in double from the same samples.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "monitor/engine.hpp"
#include "monitor/spec_parser.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet::monitor;

namespace {

constexpr int kUgvs = 4;
constexpr int kObstacles = 3;
constexpr int kSteps = 8;
constexpr double kTol = 1e-4;

// Distance of UGV s to its target at sample j; samples 6 and 7 are the best, outside F[0, 5].
double target_distance(int s, int j) {
    static const double d[kUgvs][kSteps] = {
        {0.90, 0.70, 0.80, 0.40, 0.60, 0.50, 0.01, 0.02},
        {0.30, 0.35, 0.20, 0.25, 0.40, 0.10, 0.00, 0.05},
        {1.20, 1.00, 0.90, 0.95, 0.50, 0.45, 0.03, 0.01},
        {0.60, 0.05, 0.50, 0.70, 0.80, 0.90, 0.02, 0.04},
    };
    return d[s][j];
}

Location ugv_at(int s, int j) {
    const double tx = 3.0 * s - 2.0, ty = 1.0 + 0.5 * s, a = 0.7 * j + s;
    Location l;
    l.x_m = static_cast<float>(tx + target_distance(s, j) * std::cos(a));
    l.y_m = static_cast<float>(ty + target_distance(s, j) * std::sin(a));
    l.a0 = static_cast<float>(tx);
    l.a1 = static_cast<float>(ty);
    return l;
}

Location obstacle_at(int o, int j) {
    Location l;
    l.x_m = static_cast<float>(1.0 + 2.5 * o - 0.3 * j);
    l.y_m = static_cast<float>(2.0 - 0.4 * o + 0.15 * j * (o - 1));
    l.a0 = static_cast<float>(0.3 + 0.2 * o);
    return l;
}

// min_o |x_b - x_o| - r_o for UGV s at sample j, from the stored floats.
double ref_clearance(int s, int j, double extra = 0.0) {
    const Location b = ugv_at(s, j);
    double best = INFINITY;
    for (int o = 0; o < kObstacles; ++o) {
        const Location ob = obstacle_at(o, j);
        best = std::fmin(best, std::hypot(static_cast<double>(b.x_m) - ob.x_m, static_cast<double>(b.y_m) - ob.y_m) -
                                   (static_cast<double>(ob.a0) + extra));
    }
    return best;
}

// 0.15 - |x - x*| for UGV s at sample j.
double ref_reach(int s, int j) {
    const Location b = ugv_at(s, j);
    return 0.15 - std::hypot(static_cast<double>(b.x_m) - b.a0, static_cast<double>(b.y_m) - b.a1);
}

double ref_reach_best(int s, int from, int to) {
    double best = -INFINITY;
    for (int j = from; j <= to; ++j) best = std::fmax(best, ref_reach(s, j));
    return best;
}

struct Rig {
    std::unique_ptr<CompiledSpec> spec = std::make_unique<CompiledSpec>();
    std::unique_ptr<Engine> engine = std::make_unique<Engine>();
    std::unique_ptr<Snapshot> snap = std::make_unique<Snapshot>();
    std::vector<Cell> cells;
    Population pop;
    Interval out[kUgvs + kObstacles] = {};

    Rig(const std::string& text, EvalMode mode) {
        LoadError err;
        LONGS_EQUAL_TEXT(static_cast<int>(LoadStatus::Ok),
                         static_cast<int>(load_spec(text.data(), text.size(), 1.0f, *spec, err)), err.message);
        pop.count[static_cast<int>(LocType::Ugv)] = kUgvs;
        pop.count[static_cast<int>(LocType::Obstacle)] = kObstacles;
        engine->begin(*spec, pop, nullptr, 0, mode);  // sizing query
        cells.resize(engine->cells_required() + 1);
        LONGS_EQUAL(static_cast<int>(EngineStatus::Ok),
                    static_cast<int>(engine->begin(*spec, pop, cells.data(), static_cast<std::uint32_t>(cells.size()), mode)));
    }
    void step(int j) {
        snap->reset(pop);
        for (int s = 0; s < kUgvs; ++s) snap->set(LocRef{LocType::Ugv, static_cast<AgentIndex>(s)}, ugv_at(s, j));
        for (int o = 0; o < kObstacles; ++o)
            snap->set(LocRef{LocType::Obstacle, static_cast<AgentIndex>(o)}, obstacle_at(o, j));
        LONGS_EQUAL(static_cast<int>(EngineStatus::Ok), static_cast<int>(engine->step(*snap)));
    }
    MemberReport members(std::uint8_t f = 0) {
        for (Interval& i : out) i = Interval{NAN, NAN};
        return engine->members(f, out, static_cast<SlotIndex>(kUgvs + kObstacles));
    }
};

const char* const kPhi3 = "formula phi3 = G[1, 5] forall b in ugv: forall o in obstacle: dist(b, o) >= o.r";
const char* const kPhi4 = "formula phi4 = forall b in ugv: F[0, 5] norm(b.x - b.tx, b.y - b.ty) <= 0.15";

// The spec never yields member values over the whole run (and finish()).
void check_never_available(const std::string& text) {
    for (EvalMode mode : {EvalMode::Anchored, EvalMode::Stream}) {
        Rig rig(text, mode);
        for (int j = 0; j < kSteps; ++j) {
            rig.step(j);
            CHECK_FALSE_TEXT(rig.members().available, text.c_str());
        }
        rig.engine->finish();
        CHECK_FALSE_TEXT(rig.members().available, text.c_str());
    }
}

}  // namespace

TEST_GROUP(MonitorMembers){};

TEST(MonitorMembers, BinderInsideAlwaysIsExactOnlyInTheWindowsSamples) {
    Rig rig(kPhi3, EvalMode::Anchored);
    CHECK_FALSE(rig.members().available);  // nothing stepped
    for (int j = 0; j < kSteps; ++j) {
        rig.step(j);
        const MemberReport r = rig.members();
        if (j < 1 || j > 5) {  // outside [t + 1, t + 5] for t = 0
            CHECK_FALSE(r.available);
            continue;
        }
        CHECK(r.available);
        CHECK(r.exact);
        LONGS_EQUAL(j, r.time);
        LONGS_EQUAL(kUgvs, r.count);
        for (int s = 0; s < kUgvs; ++s) {
            DOUBLES_EQUAL(ref_clearance(s, j), rig.out[s].lo, kTol);
            DOUBLES_EQUAL(rig.out[s].lo, rig.out[s].hi, 0.0);
        }
    }
    for (int s = 0; s < kUgvs; ++s) {
        const LocRef who = rig.engine->member_location(0, static_cast<SlotIndex>(s));
        CHECK(who == (LocRef{LocType::Ugv, static_cast<AgentIndex>(s)}));
    }
}

TEST(MonitorMembers, BinderInsideAlwaysInStreamModeFollowsTheLatestSample) {
    // Every time j reads samples j + 1 .. j + 5: each sample from 1 on is in some window.
    Rig rig(kPhi3, EvalMode::Stream);
    for (int j = 0; j < kSteps; ++j) {
        rig.step(j);
        const MemberReport r = rig.members();
        CHECK(r.available == (j >= 1));
        if (!r.available) continue;
        CHECK(r.exact);
        LONGS_EQUAL(j, r.time);
        for (int s = 0; s < kUgvs; ++s) DOUBLES_EQUAL(ref_clearance(s, j), rig.out[s].lo, kTol);
    }
}

TEST(MonitorMembers, BinderOverEventuallyGivesBestSoFarThenFinalAfterFinish) {
    // Trace shorter than the window: finish() evaluates the truncated window [0, 3].
    Rig rig(kPhi4, EvalMode::Anchored);
    for (int j = 0; j < 4; ++j) {
        rig.step(j);
        const MemberReport r = rig.members();
        CHECK(r.available);
        CHECK_FALSE(r.exact);
        LONGS_EQUAL(0, r.time);
        LONGS_EQUAL(kUgvs, r.count);
        for (int s = 0; s < kUgvs; ++s) {
            DOUBLES_EQUAL(ref_reach_best(s, 0, j), rig.out[s].lo, kTol);
            CHECK(std::isinf(rig.out[s].hi) && rig.out[s].hi > 0);
        }
    }
    rig.engine->finish();
    const MemberReport r = rig.members();
    CHECK(r.available);
    CHECK(r.exact);
    LONGS_EQUAL(0, r.time);
    double spec_min = INFINITY;
    for (int s = 0; s < kUgvs; ++s) {
        DOUBLES_EQUAL(ref_reach_best(s, 0, 3), rig.out[s].lo, kTol);
        DOUBLES_EQUAL(rig.out[s].lo, rig.out[s].hi, 0.0);
        spec_min = std::fmin(spec_min, rig.out[s].lo);
        CHECK(rig.engine->member_location(0, static_cast<SlotIndex>(s)) ==
              (LocRef{LocType::Ugv, static_cast<AgentIndex>(s)}));
    }
    // forall: the formula's value is the worst member's.
    CHECK(rig.engine->report(0).rho0_final);
    DOUBLES_EQUAL(spec_min, rig.engine->report(0).rho0, 1e-6);
}

TEST(MonitorMembers, BinderOverEventuallyIsExactOnceTheWindowHasPassed) {
    Rig rig(kPhi4, EvalMode::Anchored);
    for (int j = 0; j < kSteps; ++j) {
        rig.step(j);
        const MemberReport r = rig.members();
        CHECK(r.available);
        LONGS_EQUAL(0, r.time);
        CHECK(r.exact == (j >= 5));
        // Samples 6 and 7 are closer to the targets but outside F[0, 5]: not counted.
        for (int s = 0; s < kUgvs; ++s) DOUBLES_EQUAL(ref_reach_best(s, 0, j < 5 ? j : 5), rig.out[s].lo, kTol);
    }
    rig.engine->finish();
    const MemberReport r = rig.members();
    CHECK(r.exact);
    for (int s = 0; s < kUgvs; ++s) DOUBLES_EQUAL(ref_reach_best(s, 0, 5), rig.out[s].lo, kTol);
}

TEST(MonitorMembers, BinderOverEventuallyInStreamModeSlidesWithTheFinalTime) {
    Rig rig(kPhi4, EvalMode::Stream);
    for (int j = 0; j < kSteps; ++j) {
        rig.step(j);
        const MemberReport r = rig.members();
        CHECK(r.available);
        if (j < 5) {
            CHECK_FALSE(r.exact);
            continue;
        }
        CHECK(r.exact);
        LONGS_EQUAL(j - 5, r.time);
        for (int s = 0; s < kUgvs; ++s) DOUBLES_EQUAL(ref_reach_best(s, j - 5, j), rig.out[s].lo, kTol);
    }
}

TEST(MonitorMembers, ThroughNestedTemporalOperators) {
    // F[0, 2] G[1, 3]: the body is read at samples 1 .. 5.
    Rig rig("formula p = F[0, 2] G[1, 3] forall b in ugv: forall o in obstacle: dist(b, o) >= o.r", EvalMode::Anchored);
    for (int j = 0; j < kSteps; ++j) {
        rig.step(j);
        const MemberReport r = rig.members();
        CHECK(r.available == (j >= 1 && j <= 5));
        if (r.available)
            for (int s = 0; s < kUgvs; ++s) DOUBLES_EQUAL(ref_clearance(s, j), rig.out[s].lo, kTol);
    }
}

TEST(MonitorMembers, LocationFollowsTheBindersTypes) {
    // Slots in type order: ugv 0..3, then obstacle 0..2.
    Rig rig("formula p = G[0, 5] forall a in ugv | obstacle: a.x >= -100", EvalMode::Anchored);
    rig.step(0);
    const MemberReport r = rig.members();
    CHECK(r.available);
    LONGS_EQUAL(kUgvs + kObstacles, r.count);
    for (int s = 0; s < kUgvs + kObstacles; ++s) {
        const bool is_ugv = s < kUgvs;
        const LocRef who = rig.engine->member_location(0, static_cast<SlotIndex>(s));
        const LocRef want{is_ugv ? LocType::Ugv : LocType::Obstacle, static_cast<AgentIndex>(is_ugv ? s : s - kUgvs)};
        CHECK(who == want);
        const double x = is_ugv ? ugv_at(s, 0).x_m : obstacle_at(s - kUgvs, 0).x_m;
        DOUBLES_EQUAL(x + 100.0, rig.out[s].lo, kTol);
    }
}

TEST(MonitorMembers, CapacityBoundsWhatIsWritten) {
    Rig rig(kPhi3, EvalMode::Anchored);
    rig.step(0);
    rig.step(1);
    Interval out[kUgvs];
    for (Interval& i : out) i = Interval{123.0f, 123.0f};
    const MemberReport r = rig.engine->members(0, out, 2);
    CHECK(r.available);
    LONGS_EQUAL(kUgvs, r.count);  // the count is the binder's, not the capacity
    DOUBLES_EQUAL(ref_clearance(1, 1), out[1].lo, kTol);
    DOUBLES_EQUAL(123.0, out[2].lo, 0.0);
    DOUBLES_EQUAL(123.0, out[3].lo, 0.0);
    CHECK_FALSE(rig.engine->members(1, out, 2).available);  // no formula 1
}

TEST(MonitorMembers, ExistsInsideASampleIsAvailable) {
    Rig rig("formula p = G[1, 5] exists b in ugv: forall o in obstacle: dist(b, o) >= o.r", EvalMode::Anchored);
    for (int j = 0; j < 3; ++j) rig.step(j);
    const MemberReport r = rig.members();
    CHECK(r.available && r.exact);
    for (int s = 0; s < kUgvs; ++s) DOUBLES_EQUAL(ref_clearance(s, 2), rig.out[s].lo, kTol);
}

TEST(MonitorMembers, CountingOverATemporalBodyIsAvailable) {
    // Outside a sample the members are the child stream's values: any counting operator.
    Rig rig("formula p = count_sum(2) b in ugv: F[0, 5] norm(b.x - b.tx, b.y - b.ty) <= 0.15", EvalMode::Anchored);
    for (int j = 0; j < 3; ++j) rig.step(j);
    const MemberReport r = rig.members();
    CHECK(r.available);
    CHECK_FALSE(r.exact);
    for (int s = 0; s < kUgvs; ++s) DOUBLES_EQUAL(ref_reach_best(s, 0, 2), rig.out[s].lo, kTol);
}

TEST(MonitorMembers, OutermostAndHasNoMembers) {
    check_never_available(
        "formula p = (forall b in ugv: F[0, 5] norm(b.x - b.tx, b.y - b.ty) <= 0.15) and "
        "(G[1, 5] forall b in ugv: forall o in obstacle: dist(b, o) >= o.r)");
    check_never_available(
        "formula p = G[1, 5] ((forall b in ugv: forall o in obstacle: dist(b, o) >= o.r) and "
        "(forall o in obstacle: o.r >= 0))");
}

TEST(MonitorMembers, SumAvgAtleastInsideASampleHaveNoMembers) {
    const std::string body = " b in ugv: forall o in obstacle: dist(b, o) >= o.r";
    check_never_available("formula p = G[1, 5] count_sum(2)" + body);
    check_never_available("formula p = G[1, 5] count_avg(0.5)" + body);
    check_never_available("formula p = G[1, 5] atleast(2)" + body);
}

TEST(MonitorMembers, DynamicDomainHasNoMembers) {
    check_never_available(
        "formula p = G[1, 5] forall b in ugv within [0, 10] of (0, 0): forall o in obstacle: dist(b, o) >= o.r");
    check_never_available(
        "formula p = forall b in ugv within [0, 10] of (0, 0): F[0, 5] norm(b.x - b.tx, b.y - b.ty) <= 0.15");
}

TEST(MonitorMembers, OtherOutermostOperatorsHaveNoMembers) {
    check_never_available("formula p = not G[1, 5] forall b in ugv: forall o in obstacle: dist(b, o) >= o.r");
    check_never_available("formula p = G[1, 5] min b in ugv: b.x >= 0");
    check_never_available(
        "formula p = (forall b in ugv: forall o in obstacle: dist(b, o) >= o.r) U[0, 3] (forall b in ugv: b.x >= 0)");
}

TEST(MonitorMembers, ShiftedPredicateShiftsEveryMember) {
    Rig rig(std::string(kPhi3) + "\nformula phi3_far = G[1, 5] forall b in ugv: forall o in obstacle: dist(b, o) >= o.r + 1",
            EvalMode::Anchored);
    for (int j = 0; j < 6; ++j) {
        rig.step(j);
        Interval near[kUgvs], far[kUgvs];
        const MemberReport a = rig.engine->members(0, near, kUgvs);
        const MemberReport b = rig.engine->members(1, far, kUgvs);
        CHECK(a.available == (j >= 1));
        CHECK(b.available == a.available);
        if (!a.available) continue;
        for (int s = 0; s < kUgvs; ++s) {
            DOUBLES_EQUAL(-1.0, far[s].lo - near[s].lo, 1e-5);
            DOUBLES_EQUAL(ref_clearance(s, j, 1.0), far[s].lo, kTol);
        }
    }
}
