// The monitor built for 8192 locations per type (fleet_monitor_wide, 16-bit slot indices),
// as bench_monitor uses it: the spatial index at full capacity, rebuilt and repaired as the
// points move, equals a brute-force scan,
// and phi1..phi4 of specs/phi.sastl over a 1200-agent world (more slots than 8-bit indices
// can address) agree with the independent reference in both evaluation modes.
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "harness.hpp"
#include "io/read_file.hpp"
#include "monitor/domain_query.hpp"
#include "monitor/spatial_index.hpp"
#include "ref_eval.hpp"
#include "ref_spec.hpp"
#include "scaled_world.hpp"
#include "scenario/spec_text.hpp"
#include "CppUTest/TestHarness.h"

using namespace fleet::monitor;
using namespace fleet::monitor::testing;

namespace {

std::string phi1_to_phi4(double t_c_s, double t_f_s) {
    std::string text;
    CHECK_TRUE(fleet::sim::read_file(std::string(FLEET_SPECS_DIR) + "/phi.sastl", text));
    return fleet::sim::with_constants(fleet::sim::with_formulas(text, {"phi1", "phi2", "phi3", "phi4"}),
                                      {{"t_c", t_c_s}, {"t_f", t_f_s}});
}

}  // namespace

TEST_GROUP(WidePopulation){};

TEST(WidePopulation, IndicesAreSixteenBitAndCapacityIsLarge) {
    LONGS_EQUAL(2, sizeof(SlotIndex));
    LONGS_EQUAL(8192, kMaxPerType);
}

// Rebuilt each round after the points moved: small moves (most splits still hold, the tree
// is repaired in place), then large ones (most ranges rebuilt).
TEST(WidePopulation, SpatialIndexAtFullCapacityEqualsBruteForce) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> pos(0.0f, 1000.0f);
    std::uniform_real_distribution<float> step(-1.0f, 1.0f);
    auto snap = std::make_unique<Snapshot>();
    Population pop;
    pop.count[0] = static_cast<AgentIndex>(kMaxPerType);
    pop.count[2] = 300;
    CHECK(snap->reset(pop));
    auto index = std::make_unique<SpatialIndex>();
    const TypeMask types = static_cast<TypeMask>(type_bit(LocType::Uav) | type_bit(LocType::Signal));
    const SlotLayout layout(types, pop);
    LONGS_EQUAL(kMaxPerType + 300, layout.size());
    long members = 0;
    int listed = 0;
    for (int round = 0; round < 6; ++round) {
        const float move_m = round == 0 ? 0.0f : (round < 4 ? 2.0f : 300.0f);
        for (int k : {0, 2}) {
            for (AgentIndex i = 0; i < pop.count[k]; ++i) {
                const LocRef ref{static_cast<LocType>(k), i};
                const Location& was = snap->at(ref);
                const Location l = round == 0 ? Location{pos(rng), pos(rng), 0.0f, 0.0f}
                                              : Location{was.x_m + move_m * step(rng), was.y_m + move_m * step(rng), 0.0f, 0.0f};
                CHECK(snap->set(ref, l) == SampleStatus::Ok);
            }
        }
        index->build(*snap);
        for (int q = 0; q < 40; ++q) {
            const float cx = pos(rng), cy = pos(rng);
            const float d1 = q % 3 == 0 ? 0.0f : 20.0f * static_cast<float>(q % 7);
            const float d2 = d1 + 15.0f + static_cast<float>(q);
            auto got = std::make_unique<SlotMask>(layout.size());
            index->query(types, layout, cx, cy, d1, d2, *got);
            auto want = std::make_unique<SlotMask>(layout.size());
            for (SlotIndex s = 0; s < layout.size(); ++s) {
                const Location& l = snap->at(layout.at(s));
                if (in_annulus(l.x_m, l.y_m, cx, cy, d1 * d1, d2 * d2)) want->set(s);
            }
            LONGS_EQUAL(want->words, got->words);
            for (std::uint16_t w = 0; w < want->words; ++w) LONGS_EQUAL(want->word[w], got->word[w]);
            LONGS_EQUAL(want->count(), got->count());
            // Iteration (from the hit list when the members are few): every member once, in slot order.
            std::vector<SlotIndex> order;
            for_each_slot(*got, [&](SlotIndex slot) { order.push_back(slot); });
            LONGS_EQUAL(want->count(), order.size());
            for (std::size_t i = 0; i < order.size(); ++i) {
                CHECK(want->test(order[i]));
                if (i > 0) CHECK(order[i - 1] < order[i]);
            }
            listed += got->listed && got->hits * got->hits <= 4 * got->words ? 1 : 0;
            members += static_cast<long>(got->count());
        }
    }
    CHECK(members > 3000);  // the queries did find agents, in both types
    CHECK(listed > 40);     // and some results were iterated from their hit list
}

TEST(WidePopulation, PhiOneToFourAgreeWithReferenceOverTwelveHundredAgents) {
    const Trace trace = scaled_world(1200, 14, 1.0, 5);
    const std::string text = phi1_to_phi4(6.0, 13.0);
    auto spec = std::make_unique<CompiledSpec>();
    std::string err;
    CHECK_TEXT(compile(text, 1.0f, *spec, err), err.c_str());
    LONGS_EQUAL(4, spec->formula_count);
    const ref::Spec rs = ref::parse(text, 1.0);
    for (EvalMode mode : {EvalMode::Anchored, EvalMode::Stream}) {
        const EngineRun run = run_engine(*spec, trace, mode);
        CHECK(run.status == EngineStatus::Ok);
        LONGS_EQUAL(0, run.window_overflows);
        for (std::uint8_t f = 0; f < 4; ++f) {
            const std::vector<double> want = ref::robustness(*rs.formulas[f].f, trace);
            const std::size_t n = mode == EvalMode::Stream ? want.size() : 1;
            CHECK_TEXT(run.stream[f].size() >= n, spec->formulas[f].name);
            for (std::size_t j = 0; j < n; ++j) {
                char msg[160];
                std::snprintf(msg, sizeof msg, "%s at %zu: reference %g engine %g", spec->formulas[f].name, j, want[j],
                              run.stream[f][j]);
                CHECK_TEXT(agrees(want[j], run.stream[f][j]), msg);
            }
        }
    }
}
