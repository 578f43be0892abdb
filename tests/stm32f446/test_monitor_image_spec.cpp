// The monitor image's spec: the table compiled at build time (tools/spec_table, in flash) is
// what the host monitor compiles for the same scenario and formulas, and the image's engine
// cells hold its state for the scenario's population.
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "fleet_image/node_configs.hpp"
#include "images/mission_spec.hpp"
#include "io/read_file.hpp"
#include "monitor/spec_parser.hpp"
#include "scenario/mission_spec.hpp"
#include "scenario/scenario.hpp"
#include "scenario/spec_text.hpp"

#include "CppUTest/TestHarness.h"

namespace {
struct NullPort final : hal::CanPort {
    hal::CanStatus send(const hal::CanFrame&) override { return hal::CanStatus::Ok; }
    hal::CanStatus receive(hal::CanFrame&) override { return hal::CanStatus::Empty; }
    hal::CanStatus receive_until(hal::CanFrame&, hal::TimeNs) override { return hal::CanStatus::Timeout; }
    hal::CanStatus set_filters(const hal::CanFilter*, std::size_t) override { return hal::CanStatus::Ok; }
    hal::CanErrorCounters counters() const override { return {}; }
};
struct NullClock final : hal::Clock {
    hal::TimeNs now_ns() const override { return 0; }
    void sleep_until_ns(hal::TimeNs) override {}
};
}  // namespace

TEST_GROUP(MonitorImageSpec){};

TEST(MonitorImageSpec, TableIsTheHostsSpecForTheScenario) {
    fleet::sim::Scenario s;
    std::string error;
    CHECK_TEXT(fleet::sim::load_scenario(FLEET_IMAGE_SCENARIO, s, error), error.c_str());
    std::string text;
    CHECK_TRUE(fleet::sim::read_file(std::string(FLEET_SOURCE_DIR) + "/specs/phi.sastl", text));
    std::vector<std::string> names;
    std::stringstream list(FLEET_IMAGE_MONITOR_FORMULAS);
    for (std::string n; std::getline(list, n, ',');) names.push_back(n);
    const std::string source = fleet::sim::with_formulas(fleet::sim::with_scenario_constants(text, s), names);
    auto want = std::make_unique<fleet::monitor::CompiledSpec>();
    fleet::monitor::LoadError err;
    CHECK(fleet::monitor::load_spec(source.data(), source.size(), static_cast<float>(s.tick_period_ms) / 1000.0f, *want,
                                    err) == fleet::monitor::LoadStatus::Ok);
    const fleet::monitor::CompiledSpec& got = fleet::generated::kMissionSpec;
    LONGS_EQUAL(names.size(), got.formula_count);
    LONGS_EQUAL(want->node_count, got.node_count);
    LONGS_EQUAL(want->op_count, got.op_count);
    for (std::uint8_t f = 0; f < got.formula_count; ++f) STRCMP_EQUAL(names[f].c_str(), got.formulas[f].name);
    // Same evaluation: the engine plans both to the same state size (the field-by-field
    // equality of spec_table's output is tests/monitor/test_spec_table.cpp's).
    NullPort port;
    NullClock clock;
    auto a = std::make_unique<fleet::nodes::MonitorNode>(fleet::image::monitor_config(), *want, port, clock, nullptr, 0u);
    auto b = std::make_unique<fleet::nodes::MonitorNode>(fleet::image::monitor_config(), got, port, clock, nullptr, 0u);
    LONGS_EQUAL(a->engine().cells_required(), b->engine().cells_required());
}

TEST(MonitorImageSpec, EngineCellsHoldTheSpecForThePopulation) {
    NullPort port;
    NullClock clock;
    auto sizing = std::make_unique<fleet::nodes::MonitorNode>(fleet::image::monitor_config(),
                                                              fleet::generated::kMissionSpec, port, clock, nullptr, 0u);
    CHECK(fleet::monitor::EngineStatus::CellsTooFew == sizing->begin_status());
    const std::uint32_t required = sizing->engine().cells_required();
    std::printf("\n  monitor image: %u of %u engine cells needed\n", required, fleet::image::kMonitorCells);
    CHECK_TRUE(required > 0u);
    CHECK_TRUE(required <= fleet::image::kMonitorCells);
    std::vector<fleet::monitor::Cell> cells(fleet::image::kMonitorCells);
    auto node = std::make_unique<fleet::nodes::MonitorNode>(fleet::image::monitor_config(), fleet::generated::kMissionSpec,
                                                            port, clock, cells.data(), fleet::image::kMonitorCells);
    CHECK(fleet::monitor::EngineStatus::Ok == node->begin_status());
}
