// docs/design.md §7: no allocation in the monitor — not when a spec is loaded, not in begin(), not
// per sample, not in finish() — shown with the allocation counter of tests/support over the
// shipped specs on a synthetic mission at 10 Hz.
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "alloc_counter.hpp"
#include "harness.hpp"
#include "io/read_file.hpp"
#include "mission.hpp"
#include "monitor/engine.hpp"
#include "monitor/spec_parser.hpp"

using namespace fleet::monitor;
using namespace fleet::monitor::testing;

TEST_GROUP(MonitorAllocation){};

TEST(MonitorAllocation, LoadBeginStepFinishAllocateNothing) {
    std::string text;
    CHECK_TRUE(fleet::sim::read_file(std::string(FLEET_SPECS_DIR) + "/phi.sastl", text));
    MissionFaults faults;
    faults.ugv_collides = true;
    const Trace trace = synthetic_mission(0.1, 9, faults);
    // Everything the test itself needs is allocated up front.
    std::vector<Snapshot> snaps(trace.samples.size());
    for (std::size_t j = 0; j < snaps.size(); ++j) to_snapshot(trace, j, snaps[j]);
    auto spec = std::make_unique<CompiledSpec>();
    auto engine = std::make_unique<Engine>();
    std::vector<Cell> cells(200000);
    LoadError err;

    for (const EvalMode mode : {EvalMode::Stream, EvalMode::Anchored}) {
        fleet::test::AllocationWindow load;
        LONGS_EQUAL(static_cast<int>(LoadStatus::Ok), static_cast<int>(load_spec(text.data(), text.size(), 0.1f, *spec, err)));
        LONGS_EQUAL(static_cast<int>(EngineStatus::Ok),
                    static_cast<int>(engine->begin(*spec, population_of(trace), cells.data(),
                                                   static_cast<std::uint32_t>(cells.size()), mode)));
        LONGS_EQUAL(0, load.allocations());

        fleet::test::AllocationWindow steps;
        for (const Snapshot& s : snaps) LONGS_EQUAL(static_cast<int>(EngineStatus::Ok), static_cast<int>(engine->step(s)));
        LONGS_EQUAL(0, steps.allocations());
        fleet::test::AllocationWindow end;
        engine->finish();
        LONGS_EQUAL(0, end.allocations());
        LONGS_EQUAL(2001, engine->samples());
        CHECK(engine->report(static_cast<std::uint8_t>(spec->find("phi3"))).verdict == Verdict::Violated);
    }
}
