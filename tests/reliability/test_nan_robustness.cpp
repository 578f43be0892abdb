// NaN in the monitor (inf - inf in a predicate, 0 * inf per member): the formula's robustness is
// undefined - flagged, counted, and never a verdict - while the formulas beside it are unaffected.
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

struct Rig {
    std::unique_ptr<CompiledSpec> spec = std::make_unique<CompiledSpec>();
    std::unique_ptr<Engine> engine = std::make_unique<Engine>();
    std::unique_ptr<Snapshot> snap = std::make_unique<Snapshot>();
    std::vector<Cell> cells;
    Population pop;

    explicit Rig(const std::string& text) {
        LoadError err;
        LONGS_EQUAL_TEXT(static_cast<int>(LoadStatus::Ok),
                         static_cast<int>(load_spec(text.data(), text.size(), 1.0f, *spec, err)), err.message);
        pop.count[static_cast<int>(LocType::Uav)] = 3;
        engine->begin(*spec, pop, nullptr, 0, EvalMode::Anchored);
        cells.resize(engine->cells_required() + 1);
        LONGS_EQUAL(static_cast<int>(EngineStatus::Ok),
                    static_cast<int>(engine->begin(*spec, pop, cells.data(), static_cast<std::uint32_t>(cells.size()),
                                                   EvalMode::Anchored)));
    }
    void run(int samples) {
        for (int j = 0; j < samples; ++j) {
            snap->reset(pop);
            for (int u = 0; u < 3; ++u) {
                Location l;
                l.x_m = static_cast<float>(u + j);
                l.y_m = 1.0f;
                snap->set(LocRef{LocType::Uav, static_cast<AgentIndex>(u)}, l);
            }
            LONGS_EQUAL(static_cast<int>(EngineStatus::Ok), static_cast<int>(engine->step(*snap)));
        }
        engine->finish();
    }
};

}  // namespace

TEST_GROUP(NanRobustness){};

TEST(NanRobustness, InfMinusInfIsUndefinedNotViolated) {
    Rig rig("formula bad = G[0, 3] inf - inf >= 0\nformula good = G[0, 3] forall u in uav: u.y >= 0");
    rig.run(5);
    CHECK_TRUE(rig.engine->report(0).undefined);
    CHECK_FALSE(rig.engine->report(1).undefined);
    CHECK(rig.engine->report(1).verdict == Verdict::Satisfied);
    CHECK(rig.engine->nan_values() > 0);
}

TEST(NanRobustness, ANanMemberIsNotHiddenByForall) {
    // (u.x - u.x) * inf is 0 * inf = NaN for every UAV; forall used to turn it into +inf.
    Rig rig("formula bad = G[0, 3] forall u in uav: (u.x - u.x) * inf >= 0");
    rig.run(5);
    CHECK_TRUE(rig.engine->report(0).undefined);
    const FormulaReport& r = rig.engine->report(0);
    CHECK_FALSE(r.rho0 == r.rho0 && r.rho0 > 1e30f);  // never +inf "satisfied"
}
