// The batched evaluation paths of the engine (README §2.2): eval_expr_batch against
// eval_expr bit for bit on random expressions, environments and batch sizes, and the engine's
// batched rows (a predicate under binders, members of spatial operators in batches) against
// the independent reference on populations larger than one batch, binders over several types.
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "generators.hpp"
#include "harness.hpp"
#include "monitor/expr_eval.hpp"
#include "ref_eval.hpp"
#include "ref_spec.hpp"

using namespace fleet::monitor;
using namespace fleet::monitor::testing;

namespace {

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

LocRef random_ref(std::mt19937& rng, const Population& pop) {
    for (;;) {
        const std::uint8_t k = static_cast<std::uint8_t>(rng() % kTypeCount);
        if (pop.count[k] == 0) continue;
        return LocRef{static_cast<LocType>(k), static_cast<AgentIndex>(rng() % pop.count[k])};
    }
}

}  // namespace

TEST_GROUP(BatchEval){};

TEST(BatchEval, ExpressionBatchEqualsScalarBitForBit) {
    long compared = 0;
    for (std::uint32_t seed = 7001; seed <= 7200; ++seed) {
        std::mt19937 rng(seed);
        TraceShape ts;
        ts.samples = 2;
        ts.max_count = {{12, 12, 6, 6, 6}};
        ts.allow_empty_types = false;
        const Trace trace = random_trace(rng, ts);
        FormulaShape fs;
        fs.max_binders = 3;
        const std::string text = "formula phi = " + random_formula(rng, fs);
        auto spec = std::make_unique<CompiledSpec>();
        std::string err;
        CHECK_TEXT(compile(text, 1.0f, *spec, err), (err + "\n" + text).c_str());
        auto snap = std::make_unique<Snapshot>();
        to_snapshot(trace, 1, *snap);
        const Population pop = population_of(trace);
        for (std::uint16_t i = 0; i < spec->node_count; ++i) {
            const Node& node = spec->nodes[i];
            for (int trial = 0; trial < 20; ++trial) {  // the predicate or body, then the threshold
                const ExprRef e = trial % 2 == 0 ? node.expr : node.expr2;
                if (e.len == 0) continue;
                LocRef env[kMaxBinderDepth];
                for (LocRef& r : env) r = random_ref(rng, pop);
                const std::uint8_t var = static_cast<std::uint8_t>(rng() % kMaxBinderDepth);
                const std::uint8_t n = static_cast<std::uint8_t>(1 + rng() % kExprBatch);
                LocRef refs[kExprBatch];
                const Location* vary[kExprBatch];
                for (std::uint8_t j = 0; j < n; ++j) {
                    refs[j] = random_ref(rng, pop);
                    vary[j] = &snap->at(refs[j]);
                }
                float got[kExprBatch];
                eval_expr_batch(*spec, e, *snap, env, var, vary, n, got);
                float fused[kExprBatch];  // the leaf operations fused: the same bits
                eval_expr_batch(*spec, e, *snap, env, var, vary, n, fused, true);
                for (std::uint8_t j = 0; j < n; ++j) CHECK_TEXT(same_bits(got[j], fused[j]), text.c_str());
                for (std::uint8_t j = 0; j < n; ++j) {
                    LocRef scalar_env[kMaxBinderDepth];
                    for (std::uint8_t d = 0; d < kMaxBinderDepth; ++d) scalar_env[d] = env[d];
                    scalar_env[var] = refs[j];
                    const float want = eval_expr(*spec, e, *snap, scalar_env);
                    if (!same_bits(want, got[j])) {
                        char msg[200];
                        std::snprintf(msg, sizeof msg, "seed %u node %u var %u j %u: scalar %.9g batch %.9g\n", seed, i, var,
                                      j, static_cast<double>(want), static_cast<double>(got[j]));
                        FAIL((msg + text).c_str());
                    }
                    ++compared;
                }
                // A run of consecutive locations of one type (eval_expr_span, with its fused
                // leaf operations) against the scalar evaluator too.
                const LocRef at = random_ref(rng, pop);
                const AgentIndex avail = static_cast<AgentIndex>(pop.count[static_cast<std::uint8_t>(at.type)] - at.index);
                const std::uint8_t ns = static_cast<std::uint8_t>(1 + rng() % (avail < kSpanBatch ? avail : kSpanBatch));
                float span[kSpanBatch];
                eval_expr_span(*spec, e, *snap, env, var, &snap->at(at), ns, span);
                for (std::uint8_t j = 0; j < ns; ++j) {
                    LocRef scalar_env[kMaxBinderDepth];
                    for (std::uint8_t d = 0; d < kMaxBinderDepth; ++d) scalar_env[d] = env[d];
                    scalar_env[var] = LocRef{at.type, static_cast<AgentIndex>(at.index + j)};
                    const float want = eval_expr(*spec, e, *snap, scalar_env);
                    if (!same_bits(want, span[j])) {
                        char msg[200];
                        std::snprintf(msg, sizeof msg, "seed %u node %u var %u span j %u: scalar %.9g span %.9g\n", seed, i,
                                      var, j, static_cast<double>(want), static_cast<double>(span[j]));
                        FAIL((msg + text).c_str());
                    }
                    ++compared;
                }
            }
        }
    }
    std::printf("\n  batched expressions: %ld values compared\n", compared);
    CHECK(compared > 10000);
}

// Populations of up to 20 per type: rows and member sets span several batches and, for
// binders over type unions, several types within one batch. Fixed formulas put a predicate
// under binders and a temporal operator (the engine's batched rows); random ones cover the rest.
TEST(BatchEval, EngineRowsAgreeWithReferenceOnLargePopulations) {
    const char* const fixed[] = {
        "forall u in uav | ugv | target: F[0, 2] u.x - 0.5 * u.y >= 10",
        "forall a in uav: exists b in ugv | signal except a: G[0, 2] dist(a, b) >= 12",
        "exists a in ugv | obstacle: forall b in uav | ugv within [0, 30] of a: F[1, 3] abs(b.x - a.x) <= max(a.y, 20)",
        "count_avg(0.5) a in signal | uav: F[0, 1] a.x >= 20 and a.y <= 40",
        "atleast(3) u in uav: G[0, 2] min u2 in ugv | target within [0, 25] of u: dist(u, u2) <= 15",
    };
    int formulas = 0;
    for (std::uint32_t seed = 7301; seed <= 7420; ++seed) {
        std::mt19937 rng(seed);
        TraceShape ts;
        ts.samples = 8;
        ts.side_m = 60.0f;
        ts.max_count = {{20, 20, 12, 9, 9}};
        ts.allow_empty_types = seed % 4 == 0;
        const Trace trace = random_trace(rng, ts);
        FormulaShape fs;
        fs.max_binders = 2;
        fs.max_interval_ticks = 3;
        const std::size_t nf = sizeof fixed / sizeof fixed[0];
        const std::string text =
            "formula phi = " + (seed % 2 == 0 ? std::string(fixed[(seed / 2) % nf]) : random_formula(rng, fs));
        auto spec = std::make_unique<CompiledSpec>();
        std::string err;
        CHECK_TEXT(compile(text, 1.0f, *spec, err), (err + "\n" + text).c_str());
        const ref::Spec rs = ref::parse(text, 1.0);
        const std::vector<double> want = ref::robustness(*rs.formulas[0].f, trace);
        for (EvalMode mode : {EvalMode::Stream, EvalMode::Anchored}) {
            const EngineRun run = run_engine(*spec, trace, mode);
            CHECK(run.status == EngineStatus::Ok);
            const std::size_t n = mode == EvalMode::Stream ? want.size() : 1;
            LONGS_EQUAL(n, run.stream[0].size());
            for (std::size_t j = 0; j < n && j < run.stream[0].size(); ++j) {
                if (!agrees(want[j], run.stream[0][j])) {
                    char msg[160];
                    std::snprintf(msg, sizeof msg, "seed %u j=%zu: reference %.9g engine %.9g\n", seed, j, want[j],
                                  run.stream[0][j]);
                    FAIL((msg + text).c_str());
                }
            }
        }
        ++formulas;
    }
    LONGS_EQUAL(120, formulas);
}
