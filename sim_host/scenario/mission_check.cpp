#include "scenario/mission_check.hpp"

#include <memory>
#include <vector>

#include "apps/node_params.hpp"
#include "monitor/compiled_spec.hpp"
#include "scenario/mission_spec.hpp"
#include "world/world.hpp"

namespace fleet::sim {

namespace {
constexpr double kCanPosMinM = -15.5, kCanPosMaxM = 115.5;  // tools/dbc/fleet_frames.py POS_MIN/POS_MAX
}

bool check_mission(const Scenario& s, const std::string& scenario_path, const std::string& spec_path,
                   std::string& error) {
    const World world(s);
    for (const auto* bodies : {&world.uavs(), &world.ugvs()}) {
        for (std::size_t i = 0; i < bodies->size(); ++i) {
            const Body& b = (*bodies)[i];
            if (b.x_m < kCanPosMinM || b.x_m > kCanPosMaxM || b.y_m < kCanPosMinM || b.y_m > kCanPosMaxM) {
                error = scenario_path + ": " + (bodies == &world.uavs() ? "uav" : "ugv") + " " + std::to_string(i) +
                        " starts at (" + std::to_string(b.x_m) + ", " + std::to_string(b.y_m) +
                        "), outside the CAN position range [-15.5, 115.5] m (check uav_start/ugv_start spacing)";
                return false;
            }
        }
    }
    if (spec_path.empty()) return true;
    auto spec = std::make_unique<monitor::CompiledSpec>();
    std::vector<std::string> names;
    if (!load_mission_spec(spec_path, s, *spec, names, error)) return false;
    if (names.size() > can::MonRobustness::kInstances) {
        error = spec_path + ": " + std::to_string(names.size()) + " formulas, the CAN plan has IDs for " +
                std::to_string(can::MonRobustness::kInstances);
        return false;
    }
    bool advice_formula_found = false;
    for (const std::string& n : names) advice_formula_found = advice_formula_found || n == s.advice.formula;
    if (!advice_formula_found) {
        error = scenario_path + ": monitor.advice.formula: '" + s.advice.formula + "' is not a formula of " + spec_path;
        return false;
    }
    // The monitor's engine over this population, in the cells the host monitor gives it.
    monitor::Population pop;
    pop.count[static_cast<std::uint8_t>(monitor::LocType::Uav)] = static_cast<monitor::AgentIndex>(s.uavs);
    pop.count[static_cast<std::uint8_t>(monitor::LocType::Ugv)] = static_cast<monitor::AgentIndex>(s.ugvs);
    pop.count[static_cast<std::uint8_t>(monitor::LocType::Signal)] = static_cast<monitor::AgentIndex>(s.signals.size());
    pop.count[static_cast<std::uint8_t>(monitor::LocType::Obstacle)] =
        static_cast<monitor::AgentIndex>(s.obstacles.size());
    std::vector<monitor::Cell> cells(nodes::MonitorNode::kHostCells);
    auto engine = std::make_unique<monitor::Engine>();
    const monitor::EngineStatus st =
        engine->begin(*spec, pop, cells.data(), nodes::MonitorNode::kHostCells, monitor::EvalMode::Anchored);
    if (st != monitor::EngineStatus::Ok) {
        error = scenario_path + ": the monitor's engine cannot run " + spec_path + " for this mission (status " +
                std::to_string(static_cast<int>(st)) + ", needs " + std::to_string(engine->cells_required()) +
                " cells of " + std::to_string(nodes::MonitorNode::kHostCells) +
                "): a shorter mission or a longer tick_period_ms";
        return false;
    }
    return true;
}

}  // namespace fleet::sim
