// The online engine against the offline reference on seeded random formulas over random
// traces: every final rho(phi, j) of the stream within 1e-4 (relative above 1), the anchored
// mode's rho(phi, 0) likewise, every reported bound containing the value it bounds, and every
// early verdict equal to the final one.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "generators.hpp"
#include "harness.hpp"
#include "ref_eval.hpp"
#include "ref_spec.hpp"

using namespace fleet::monitor;
using namespace fleet::monitor::testing;

namespace {

struct Tally {
    int formulas = 0;
    int values = 0;
    int finite = 0;
    int bounds = 0;
    int early = 0;
};

// lo <= v <= hi, with the agreement tolerance on finite ends.
bool within(double v, double lo, double hi) {
    if (v >= lo && v <= hi) return true;
    if (std::isinf(v)) return false;
    const double slack = 1e-4 * std::max(1.0, std::fabs(v));
    return (std::isinf(lo) ? v >= lo : v >= lo - slack) && (std::isinf(hi) ? v <= hi : v <= hi + slack);
}

// Checks one formula text on one trace; CHECK_TEXT failures name the seed and the formula.
void check_formula(const std::string& text, const Trace& trace, const std::string& tag, Tally& tally) {
    const std::string spec_text = "formula phi = " + text;
    auto spec = std::make_unique<CompiledSpec>();
    std::string err;
    const bool ok = compile(spec_text, static_cast<float>(trace.period_s), *spec, err);
    CHECK_TEXT(ok, (tag + ": " + err + "\n" + text).c_str());
    const ref::Spec rs = ref::parse(spec_text, trace.period_s);
    const std::vector<double> expected = ref::robustness(*rs.formulas[0].f, trace);

    const EngineRun run = run_engine(*spec, trace, EvalMode::Stream);
    CHECK_TEXT(run.status == EngineStatus::Ok, (tag + ": engine status\n" + text).c_str());
    LONGS_EQUAL_TEXT(0, run.window_overflows, (tag + "\n" + text).c_str());
    LONGS_EQUAL_TEXT(expected.size(), run.stream[0].size(), (tag + ": stream length\n" + text).c_str());
    for (std::size_t j = 0; j < expected.size() && j < run.stream[0].size(); ++j) {
        if (!agrees(expected[j], run.stream[0][j])) {
            char msg[160];
            std::snprintf(msg, sizeof msg, ": j=%zu reference %.9g engine %.9g\n", j, expected[j], run.stream[0][j]);
            FAIL((tag + msg + text).c_str());
        }
        ++tally.values;
        if (std::isfinite(expected[j])) ++tally.finite;
    }
    // Bounds reported before a time was final contain its final value.
    for (const BoundRecord& b : run.bounds[0]) {
        if (b.time >= expected.size()) continue;
        const double v = expected[b.time];
        if (!within(v, b.lo, b.hi)) {
            char msg[200];
            std::snprintf(msg, sizeof msg, ": after %u samples bound [%.9g, %.9g] for j=%u excludes %.9g\n",
                          b.after_samples, b.lo, b.hi, b.time, v);
            FAIL((tag + msg + text).c_str());
        }
        ++tally.bounds;
    }
    if (!expected.empty()) {
        const FormulaReport& r = run.reports[0];
        CHECK_TEXT(r.rho0_final, (tag + "\n" + text).c_str());
        const Verdict want = expected[0] >= 0.0 ? Verdict::Satisfied : Verdict::Violated;
        // A value within rounding of 0 may land either side.
        if (std::fabs(expected[0]) > 1e-4) CHECK_TEXT(r.verdict == want, (tag + ": verdict\n" + text).c_str());
        if (r.decided_at < trace.samples.size()) ++tally.early;
    }
    // Anchored mode: only rho(phi, 0), same value.
    const EngineRun anchored = run_engine(*spec, trace, EvalMode::Anchored);
    CHECK_TEXT(anchored.status == EngineStatus::Ok, (tag + ": anchored status\n" + text).c_str());
    LONGS_EQUAL_TEXT(0, anchored.window_overflows, (tag + ": anchored\n" + text).c_str());
    if (!expected.empty()) {
        LONGS_EQUAL_TEXT(1, anchored.stream[0].size(), (tag + ": anchored length\n" + text).c_str());
        if (!anchored.stream[0].empty() && !agrees(expected[0], anchored.stream[0][0])) {
            char msg[160];
            std::snprintf(msg, sizeof msg, ": anchored reference %.9g engine %.9g\n", expected[0], anchored.stream[0][0]);
            FAIL((tag + msg + text).c_str());
        }
    }
    ++tally.formulas;
}

}  // namespace

TEST_GROUP(MonitorAgreement){};

TEST(MonitorAgreement, NestedTemporalOperators) {
    // Deeper temporal nesting: pending children with inexact bounds under F, G, U and C.
    Tally tally;
    for (std::uint32_t seed = 5001; seed <= 5300; ++seed) {
        std::mt19937 rng(seed);
        TraceShape ts;
        ts.samples = 14 + static_cast<int>(seed % 11);
        ts.allow_empty_types = false;
        const Trace trace = random_trace(rng, ts);
        FormulaShape fs;
        fs.temporal_heavy = true;
        fs.max_temporal_depth = 3;
        fs.max_nodes = 8;
        const std::string text = random_formula(rng, fs);
        check_formula(text, trace, "seed " + std::to_string(seed), tally);
    }
    std::printf("\n  nested temporal: %d formulas, %d stream values (%d finite), %d bounds checked\n", tally.formulas,
                tally.values, tally.finite, tally.bounds);
}

TEST(MonitorAgreement, UntilAndBooleansOverPendingChildren) {
    // Temporal children on both sides: their bounds are inexact while pending, which is where
    // the bound rules of U, and, or, not and C do real work.
    Tally tally;
    std::mt19937 rng(77);
    const char* const temporal[] = {"F", "G"};
    const char* const joins[] = {" U[%d, %d] ", " and ", " or "};
    for (int i = 0; i < 400; ++i) {
        TraceShape ts;
        ts.samples = 10 + i % 17;
        ts.allow_empty_types = false;
        ts.max_count = {{3, 1, 1, 1, 1}};
        const Trace trace = random_trace(rng, ts);
        auto w = [&](int hi) { return static_cast<int>(rng() % static_cast<unsigned>(hi + 1)); };
        const int a1 = w(2), b1 = a1 + w(3), a2 = w(2), b2 = a2 + w(3), a = w(2), b = a + w(4);
        char join[32];
        std::snprintf(join, sizeof join, joins[i % 3], a, b);
        char text[256];
        std::snprintf(text, sizeof text, "%sforall u in uav: (%s[%d, %d] u.x >= %d)%s(%s[%d, %d] u.y >= %d)",
                      i % 4 == 0 ? "not " : "", temporal[rng() % 2], a1, b1, w(30), join, temporal[rng() % 2], a2, b2,
                      w(30));
        check_formula(text, trace, "until case " + std::to_string(i), tally);
    }
    std::printf("\n  pending children: %d formulas, %d bounds checked\n", tally.formulas, tally.bounds);
}

TEST(MonitorAgreement, RandomFormulasOverRandomTraces) {
    Tally tally;
    std::vector<std::pair<std::string, int>> coverage;
    for (const char* op : {"not ", " and ", " or ", "F[", "G[", " U[", "forall ", "exists ", "count_sum(", "count_avg(",
                           "atleast(", "(min v", "(max v", "(sum v", "(avg v", " within ", " of (", " except ", "dist(",
                           "norm(", "|", "min(", "max(", " * ", "true", "false", " | ", "!", "any", "inf]"})
        coverage.emplace_back(op, 0);
    for (std::uint32_t seed = 1; seed <= 1200; ++seed) {
        std::mt19937 rng(seed);
        TraceShape ts;
        ts.period_s = seed % 3 == 0 ? 0.5 : 1.0;
        ts.samples = 12 + static_cast<int>(seed % 19);
        const Trace trace = random_trace(rng, ts);
        FormulaShape fs;
        fs.period_s = ts.period_s;
        fs.max_interval_ticks = seed % 4 == 1 ? 9 : 4;  // some windows longer than most deques get
        const std::string text = random_formula(rng, fs);
        for (auto& op : coverage)
            if (text.find(op.first) != std::string::npos) ++op.second;
        check_formula(text, trace, "seed " + std::to_string(seed), tally);
    }
    std::printf("\n  agreement: %d formulas, %d stream values (%d finite), %d bounds checked, %d early verdicts\n",
                tally.formulas, tally.values, tally.finite, tally.bounds, tally.early);
    CHECK(tally.formulas >= 1000);
    // The generator reached every operator, many times.
    for (const auto& op : coverage) {
        std::printf("  %-12s %d\n", op.first.c_str(), op.second);
        CHECK_TEXT(op.second >= 20, op.first.c_str());
    }
}
