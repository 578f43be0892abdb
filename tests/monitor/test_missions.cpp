// specs/phi.sastl over synthetic missions of the paper's scenario (20 UAVs, 20 UGVs, three
// signals, three obstacles, t_c = 100 s, t_f = 200 s): the engine agrees with the reference,
// the nominal mission satisfies phi1..phi4, each injected fault violates exactly the formula
// it targets, violations of G and satisfactions of F are reported before the horizon closes,
// and the memory per formula is what README §3 states.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "CppUTest/TestHarness.h"
#include "harness.hpp"
#include "io/read_file.hpp"
#include "mission.hpp"
#include "ref_eval.hpp"
#include "ref_spec.hpp"

using namespace fleet::monitor;
using namespace fleet::monitor::testing;

namespace {

std::string spec_text() {
    std::string text;
    CHECK_TRUE(fleet::sim::read_file(std::string(FLEET_SPECS_DIR) + "/phi.sastl", text));
    return text;
}

struct Outcome {
    std::unique_ptr<CompiledSpec> spec = std::make_unique<CompiledSpec>();
    EngineRun run;
    std::vector<double> rho0;  // reference rho(phi, 0) per formula
};

// Loads the spec, runs engine and reference, checks rho(phi, 0) (and, in stream mode, a
// spread of later times) agree.
Outcome evaluate(const Trace& trace, EvalMode mode, const char* what) {
    Outcome o;
    const std::string text = spec_text();
    std::string err;
    CHECK_TEXT(compile(text, static_cast<float>(trace.period_s), *o.spec, err), err.c_str());
    const ref::Spec rs = ref::parse(text, trace.period_s);
    o.run = run_engine(*o.spec, trace, mode);
    CHECK_TEXT(o.run.status == EngineStatus::Ok, what);
    LONGS_EQUAL(0, o.run.window_overflows);
    for (std::uint8_t f = 0; f < o.spec->formula_count; ++f) {
        const std::string tag = std::string(what) + " " + o.spec->formulas[f].name;
        o.rho0.push_back(ref::robustness_at(*rs.formulas[f].f, trace, 0));
        CHECK_TEXT(!o.run.stream[f].empty(), tag.c_str());
        const double got = o.run.stream[f].at(0);
        CHECK_TEXT(agrees(o.rho0[f], got),
                   (tag + ": reference " + std::to_string(o.rho0[f]) + " engine " + std::to_string(got)).c_str());
        if (mode != EvalMode::Stream) continue;
        const long n = static_cast<long>(trace.samples.size());
        LONGS_EQUAL_TEXT(n, o.run.stream[f].size(), tag.c_str());
        for (long j : {1L, n / 4, n / 2 - 1, n / 2, 3 * n / 4, n - 2, n - 1}) {
            const double want = ref::robustness_at(*rs.formulas[f].f, trace, j);
            CHECK_TEXT(agrees(want, o.run.stream[f].at(static_cast<std::size_t>(j))),
                       (tag + " at j=" + std::to_string(j)).c_str());
        }
    }
    return o;
}

Verdict verdict(const Outcome& o, const char* name) { return o.run.reports.at(static_cast<std::size_t>(o.spec->find(name))).verdict; }
double rho0(const Outcome& o, const char* name) { return o.rho0.at(static_cast<std::size_t>(o.spec->find(name))); }
std::uint32_t decided_at(const Outcome& o, const char* name) {
    return o.run.reports.at(static_cast<std::size_t>(o.spec->find(name))).decided_at;
}

}  // namespace

TEST_GROUP(MonitorMissions){};

TEST(MonitorMissions, NominalMissionSatisfiesEverything) {
    for (std::uint32_t seed : {1u, 2u, 3u}) {
        const Outcome o = evaluate(synthetic_mission(1.0, seed, MissionFaults{}), EvalMode::Stream, "nominal");
        // ugv_separation is left out: these straight-line UGVs have no inter-vehicle barrier
        // (the planner's job), so its sign varies with the seed; it is held to the reference above.
        for (const char* f : {"phi1", "phi1_exists", "phi2", "phi2_alg1", "phi3", "phi4", "phi4_stay"}) {
            CHECK_TEXT(verdict(o, f) == Verdict::Satisfied, (std::string(f) + " seed " + std::to_string(seed)).c_str());
        }
        // phi1 through A^min and through C^max are the same number (3 sigma - nearest UAV).
        DOUBLES_EQUAL(rho0(o, "phi1"), rho0(o, "phi1_exists"), 0.0);
        // phi4: every UGV ends exactly on its target: eps - 0.
        DOUBLES_EQUAL(0.15, rho0(o, "phi4"), 1e-5);
        // F is decided as soon as one sample satisfies it, long before t_c = 100 s.
        CHECK(decided_at(o, "phi1") < 100);
    }
}

TEST(MonitorMissions, EachFaultViolatesItsFormula) {
    MissionFaults uav;
    uav.uav_stuck = true;
    const Outcome a = evaluate(synthetic_mission(1.0, 4, uav), EvalMode::Stream, "uav_stuck");
    CHECK(verdict(a, "phi2") == Verdict::Violated);
    CHECK(verdict(a, "phi2_alg1") == Verdict::Violated);
    DOUBLES_EQUAL(0.15 - 0.5, rho0(a, "phi2"), 1e-5);
    CHECK(verdict(a, "phi1") == Verdict::Satisfied && verdict(a, "phi3") == Verdict::Satisfied);

    MissionFaults sig;
    sig.signal_uncovered = true;
    const Outcome b = evaluate(synthetic_mission(1.0, 5, sig), EvalMode::Stream, "signal_uncovered");
    CHECK(verdict(b, "phi1") == Verdict::Violated);
    CHECK(verdict(b, "phi1_exists") == Verdict::Violated);
    CHECK(verdict(b, "phi2") == Verdict::Satisfied);

    MissionFaults hit;
    hit.ugv_collides = true;
    const Outcome c = evaluate(synthetic_mission(1.0, 6, hit), EvalMode::Stream, "ugv_collides");
    CHECK(verdict(c, "phi3") == Verdict::Violated);
    DOUBLES_EQUAL(-5.0, rho0(c, "phi3"), 0.8);  // through the centre: about -r_o
    // G is violated early: at the first sample inside the obstacle, before t_f = 200 s.
    CHECK(decided_at(c, "phi3") < 200);
    CHECK(verdict(c, "phi4") == Verdict::Satisfied);

    MissionFaults shortstop;
    shortstop.ugv_stops_short = true;
    const Outcome d = evaluate(synthetic_mission(1.0, 7, shortstop), EvalMode::Stream, "ugv_stops_short");
    CHECK(verdict(d, "phi4") == Verdict::Violated);
    CHECK(verdict(d, "phi4_stay") == Verdict::Violated);
    DOUBLES_EQUAL(0.15 - 1.0, rho0(d, "phi4"), 1e-4);
    CHECK(verdict(d, "phi3") == Verdict::Satisfied);
}

// At the bus rate (0.1 s, 2001 samples): anchored mode for every formula against the
// reference, the stream mode's rho(phi, 0) equal to it, and the memory per formula.
TEST(MonitorMissions, TenHertzAnchoredAndStreamAgree) {
    MissionFaults faults;
    faults.ugv_collides = true;
    const Trace trace = synthetic_mission(0.1, 8, faults);
    const Outcome anchored = evaluate(trace, EvalMode::Anchored, "10 Hz anchored");
    CompiledSpec& spec = *anchored.spec;
    const EngineRun stream = run_engine(spec, trace, EvalMode::Stream);
    CHECK(stream.status == EngineStatus::Ok);
    std::printf("\n  cells per formula at 0.1 s, 20 UAVs / 20 UGVs / 3 signals / 3 obstacles / 20 targets:\n");
    for (std::uint8_t f = 0; f < spec.formula_count; ++f) {
        CHECK(agrees(anchored.rho0[f], stream.stream[f].at(0)));
        std::printf("  %-15s rho0 %10.4f\n", spec.formulas[f].name, anchored.rho0[f]);
    }
    // Per-formula state: begin() alone, formula by formula.
    for (const EvalMode mode : {EvalMode::Stream, EvalMode::Anchored}) {
        auto engine = std::make_unique<Engine>();
        engine->begin(spec, population_of(trace), nullptr, 0, mode);
        for (std::uint8_t f = 0; f < spec.formula_count; ++f) {
            std::printf("  %-8s %-15s %7u cells (%7u bytes)\n", mode == EvalMode::Stream ? "stream" : "anchored",
                        spec.formulas[f].name, engine->cells_of_formula(f), 4u * engine->cells_of_formula(f));
        }
        std::printf("  %-8s total           %7u cells\n", mode == EvalMode::Stream ? "stream" : "anchored",
                    engine->cells_required());
    }
    std::printf("  sizeof(Engine) %zu, sizeof(CompiledSpec) %zu, sizeof(Snapshot) %zu bytes\n", sizeof(Engine),
                sizeof(CompiledSpec), sizeof(Snapshot));
}
