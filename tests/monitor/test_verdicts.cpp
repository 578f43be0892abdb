// Timing of the online engine (README §1.6-1.7): a value is final exactly H samples after its
// time, bounds before that tighten monotonically and contain it, and F/G/U/C verdicts are
// decided as soon as the seen samples decide them. Also: a sample of the wrong population is
// rejected and counted without advancing time.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "harness.hpp"
#include "monitor/engine.hpp"

using namespace fleet::monitor;
using namespace fleet::monitor::testing;

namespace {

struct Emission {
    std::uint32_t time;
    float value;
    std::uint32_t samples_when_emitted;
};

struct Recorder {
    const Engine* engine = nullptr;
    std::vector<Emission> out;
};

void record(void* ctx, std::uint8_t, std::uint32_t time, float rho) {
    auto* r = static_cast<Recorder*>(ctx);
    r->out.push_back(Emission{time, rho, r->engine->samples()});
}

// Steps UAVs along x[i][j] (y = 0) and returns the report history of formula 0.
struct Run {
    std::vector<FormulaReport> after;  // after[k]: report after k + 1 samples
    FormulaReport final_report;
    std::vector<Emission> emitted;
};

// finish_budget 0: finish(); otherwise finish_step(finish_budget) until done (calls counted).
Run drive(const std::string& formula, const std::vector<std::vector<float>>& x, std::uint32_t finish_budget = 0,
          int* finish_calls = nullptr) {
    auto spec = std::make_unique<CompiledSpec>();
    std::string err;
    CHECK_TEXT(compile("formula p = " + formula, 1.0f, *spec, err), err.c_str());
    Population pop;
    pop.count[0] = static_cast<std::uint8_t>(x.size());
    auto engine = std::make_unique<Engine>();
    std::vector<Cell> cells(4096);
    LONGS_EQUAL(static_cast<int>(EngineStatus::Ok),
                static_cast<int>(engine->begin(*spec, pop, cells.data(), static_cast<std::uint32_t>(cells.size()))));
    Recorder rec;
    rec.engine = engine.get();
    engine->set_sink(&record, &rec);
    Run run;
    auto snap = std::make_unique<Snapshot>();
    for (std::size_t j = 0; j < x[0].size(); ++j) {
        snap->reset(pop);
        for (std::size_t i = 0; i < x.size(); ++i) snap->set(LocRef{LocType::Uav, static_cast<std::uint8_t>(i)}, Location{x[i][j], 0, 0, 0});
        engine->step(*snap);
        run.after.push_back(engine->report(0));
    }
    if (finish_budget == 0) {
        engine->finish();
    } else {
        bool done = false;
        int calls = 0;
        while (!done && calls < 100000) {
            LONGS_EQUAL(static_cast<int>(EngineStatus::Ok), static_cast<int>(engine->finish_step(finish_budget, done)));
            ++calls;
        }
        if (finish_calls != nullptr) *finish_calls = calls;
        LONGS_EQUAL(static_cast<int>(EngineStatus::Finished), static_cast<int>(engine->step(*snap)));
    }
    run.final_report = engine->report(0);
    run.emitted = rec.out;
    return run;
}

}  // namespace

TEST_GROUP(MonitorVerdicts){};

TEST(MonitorVerdicts, ValuesAreFinalExactlyHorizonSamplesLater) {
    // H = 4: rho(j) is emitted when sample j + 4 has been stepped; the last 4 at finish().
    const Run r = drive("forall u in uav: G[2, 4] u.x >= 0", {{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}});
    LONGS_EQUAL(10, r.emitted.size());
    for (std::uint32_t j = 0; j < 6; ++j) {
        LONGS_EQUAL(j, r.emitted[j].time);
        LONGS_EQUAL(j + 5, r.emitted[j].samples_when_emitted);
        DOUBLES_EQUAL(j + 3.0, r.emitted[j].value, 0.0);  // min of x on [j + 2, j + 4]
    }
    DOUBLES_EQUAL(10.0, r.emitted[7].value, 0.0);   // truncated: [9, 9]
    CHECK(std::isinf(r.emitted[8].value) && r.emitted[8].value > 0);  // empty window: +inf
}

TEST(MonitorVerdicts, AlwaysIsViolatedAtTheFirstBadSample) {
    std::vector<float> x(60, 3.0f);
    x[10] = -2.0f;
    x[30] = -4.0f;
    const Run r = drive("forall u in uav: G[0, 50] u.x >= 0", {x});
    // Undecided before sample 10, violated right after it, with upper bound -2 ...
    for (std::size_t k = 0; k < 10; ++k) CHECK(r.after[k].verdict == Verdict::Pending);
    CHECK(r.after[10].verdict == Verdict::Violated);
    LONGS_EQUAL(11, r.after[10].decided_at);
    DOUBLES_EQUAL(-2.0, r.after[10].bounds.hi, 0.0);
    // ... the upper bound keeps falling with what is seen, and the final value is its last.
    DOUBLES_EQUAL(-4.0, r.after[30].bounds.hi, 0.0);
    CHECK(std::isinf(r.after[30].bounds.lo));
    DOUBLES_EQUAL(-4.0, r.final_report.rho0, 0.0);
    CHECK(r.final_report.verdict == Verdict::Violated);
    LONGS_EQUAL(11, r.final_report.decided_at);
}

TEST(MonitorVerdicts, EventuallyIsSatisfiedAtTheFirstGoodSample) {
    std::vector<float> x(60, -1.0f);
    x[7] = 0.5f;
    x[20] = 2.0f;
    const Run r = drive("forall u in uav: F[0, 50] u.x >= 0", {x});
    CHECK(r.after[6].verdict == Verdict::Pending);
    CHECK(r.after[7].verdict == Verdict::Satisfied);
    LONGS_EQUAL(8, r.after[7].decided_at);
    // Lower bounds only rise while time 0 is open; the final value is the largest seen.
    for (std::size_t k = 1; k < 50; ++k) CHECK(r.after[k].bounds.lo >= r.after[k - 1].bounds.lo);
    DOUBLES_EQUAL(2.0, r.final_report.rho0, 0.0);
}

TEST(MonitorVerdicts, ForallOverEventuallyWaitsForTheLastAgent) {
    // phi2's shape: min over UAVs of max over time. UAV 0 gets there at 5, UAV 1 at 9.
    std::vector<float> a(30, -1.0f), b(30, -1.0f);
    a[5] = 1.0f;
    b[9] = 3.0f;
    const Run r = drive("forall u in uav: F[0, 20] u.x >= 0", {a, b});
    CHECK(r.after[8].verdict == Verdict::Pending);
    CHECK(r.after[9].verdict == Verdict::Satisfied);
    DOUBLES_EQUAL(1.0, r.after[9].bounds.lo, 0.0);
    DOUBLES_EQUAL(1.0, r.final_report.rho0, 0.0);
}

TEST(MonitorVerdicts, UntilIsDecidedWhenItsGoalArrivesInTime) {
    // Spatial operators around an until: for u = UAV 0 (x = 1 throughout) the goal is UAV 1,
    // reached at sample 4 with 2: min(2, 1) = 1. For u = UAV 1 the hold x = -1 fails at once:
    // -1. forall takes the worse: -1.
    std::vector<float> hold(30, 1.0f), goal(30, -1.0f);
    goal[4] = 2.0f;
    const Run r = drive("forall u in uav: exists v in uav except u: u.x >= 0 U[0, 20] v.x >= 0", {hold, goal});
    DOUBLES_EQUAL(-1.0, r.final_report.rho0, 0.0);
    CHECK(r.after[0].verdict == Verdict::Violated);  // u = UAV 1's hold failed at sample 0
    const Run s = drive("forall u in uav: u.x >= 0 U[0, 20] u.x >= 5", {{1, 1, 1, 6, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1}});
    CHECK(s.after[2].verdict == Verdict::Pending);
    CHECK(s.after[3].verdict == Verdict::Satisfied);  // min(6 - 5, min rho1 = 1) = 1 >= 0
    DOUBLES_EQUAL(1.0, s.after[3].bounds.lo, 0.0);
    DOUBLES_EQUAL(1.0, s.final_report.rho0, 0.0);
    // A failing hold before the goal makes it violated as soon as rho1 < 0 is seen.
    const Run v = drive("forall u in uav: u.x >= 0 U[0, 20] u.x >= 5", {{1, 1, -3, 6, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1}});
    CHECK(v.after[1].verdict == Verdict::Pending);
    CHECK(v.after[2].verdict == Verdict::Violated);
    DOUBLES_EQUAL(-3.0, v.final_report.rho0, 0.0);
}

TEST(MonitorVerdicts, WrongPopulationIsRejectedAndCounted) {
    auto spec = std::make_unique<CompiledSpec>();
    std::string err;
    CHECK(compile("formula p = forall u in uav: G[0, 5] u.x >= 0", 1.0f, *spec, err));
    Population pop;
    pop.count[0] = 2;
    auto engine = std::make_unique<Engine>();
    std::vector<Cell> cells(512);
    engine->begin(*spec, pop, cells.data(), 512);
    auto snap = std::make_unique<Snapshot>();
    Population other;
    other.count[0] = 3;
    snap->reset(other);
    LONGS_EQUAL(static_cast<int>(EngineStatus::PopulationMismatch), static_cast<int>(engine->step(*snap)));
    LONGS_EQUAL(1, engine->rejected_samples());
    LONGS_EQUAL(0, engine->samples());
    snap->reset(pop);
    LONGS_EQUAL(static_cast<int>(EngineStatus::Ok), static_cast<int>(engine->step(*snap)));
    LONGS_EQUAL(1, engine->samples());
    engine->finish();
    LONGS_EQUAL(static_cast<int>(EngineStatus::Finished), static_cast<int>(engine->step(*snap)));
    // Non-finite input never reaches the engine: the snapshot refuses it.
    LONGS_EQUAL(static_cast<int>(SampleStatus::NotFinite),
                static_cast<int>(snap->set(LocRef{LocType::Uav, 0}, Location{NAN, 0, 0, 0})));
    LONGS_EQUAL(1, snap->rejected_not_finite());
}

// The monitor node spreads finishing over the end SYNC and its repeats (finish_step with a
// budget): whatever the budget, the closing writes the same outputs in the same order and ends
// in the same report as finish() at once; a small budget really takes several calls.
TEST(MonitorVerdicts, FinishInPartsEqualsFinishAtOnce) {
    const std::vector<std::string> formulas = {
        "F[0, 8] G[0, 5] forall u in uav: u.x <= 2",
        "forall u in uav: F[2, 9] G[0, 6] u.x >= 1",
        "G[0, 4] (forall u in uav: u.x <= 3) U[1, 7] (exists u in uav: u.x >= 2.5)",
        "F[0, 3] forall u in uav: u.x >= 0",
    };
    std::vector<std::vector<float>> x(3, std::vector<float>(14));
    for (std::size_t i = 0; i < x.size(); ++i) {
        for (std::size_t j = 0; j < x[i].size(); ++j) x[i][j] = 0.3f * static_cast<float>((j * (i + 2) + 3 * i) % 11);
    }
    for (const std::string& f : formulas) {
        const Run whole = drive(f, x);
        for (const std::uint32_t budget : {1u, 2u, 5u, 40u}) {
            int calls = 0;
            const Run parts = drive(f, x, budget, &calls);
            LONGS_EQUAL(whole.emitted.size(), parts.emitted.size());
            for (std::size_t e = 0; e < whole.emitted.size(); ++e) {
                LONGS_EQUAL(whole.emitted[e].time, parts.emitted[e].time);
                DOUBLES_EQUAL(whole.emitted[e].value, parts.emitted[e].value, 0.0);
            }
            CHECK(whole.final_report.rho0_final && parts.final_report.rho0_final);
            DOUBLES_EQUAL(whole.final_report.rho0, parts.final_report.rho0, 0.0);
            LONGS_EQUAL(static_cast<int>(whole.final_report.verdict), static_cast<int>(parts.final_report.verdict));
            LONGS_EQUAL(whole.final_report.decided_at, parts.final_report.decided_at);
            if (budget == 1) CHECK_TEXT(calls > 1, f.c_str());  // the closing ticks were spread
        }
    }
}
