#pragma once
// A mission scenario (paper §4 and its variants): fleet, signals, obstacles, timing and
// every controller parameter, read from a human-editable JSON file. Loading validates
// everything and reports the first problem with the JSON path of the offending value.
#include <cstdint>
#include <string>
#include <vector>

#include "coverage/coverage_params.hpp"
#include "planner/planner_params.hpp"

namespace fleet::sim {

struct SignalSpec {
    double x_m = 0, y_m = 0, sigma_m = 1;
};

struct ObstacleSpec {
    double x_m = 0, y_m = 0, radius_m = 1, vel_x_mps = 0, vel_y_mps = 0;
};

enum class StartKind : std::uint8_t { Uniform, Base, Formation };

struct StartSpec {
    StartKind kind = StartKind::Uniform;
    double spacing_m = 2.0;  ///< Formation: grid spacing around the base
};

enum class MonitorMode : std::uint8_t { Monitored, Baseline };

struct Scenario {
    std::string name;
    std::string description;
    std::uint32_t seed = 1;
    int uavs = 20;
    int ugvs = 20;
    int tick_period_ms = 100;
    double t_c_s = 100;
    double t_f_s = 200;
    double epsilon_m = 0.15;
    double base_x_m = 80, base_y_m = 0;
    StartSpec uav_start{StartKind::Uniform, 2.0};
    StartSpec ugv_start{StartKind::Base, 2.0};
    std::vector<SignalSpec> signals;
    std::vector<ObstacleSpec> obstacles;
    coverage::CoverageParams coverage;
    planner::PlannerParams planner;
    MonitorMode monitor_mode = MonitorMode::Monitored;
    double warning_level_m = 0.5;  ///< monitored mode: advise a UGV whose phi3 robustness falls below this
    int node_timeout_ms = 2000;    ///< lockstep: how long the time master waits for a node's frames

    int ticks_to_tc() const { return static_cast<int>(t_c_s * 1000.0 / tick_period_ms + 0.5); }
    int ticks_to_tf() const { return static_cast<int>(t_f_s * 1000.0 / tick_period_ms + 0.5); }
};

/// Parses and validates; on failure returns false with a message like
/// "paper.json: obstacles[2].r: must be > 0 (got -1)".
bool load_scenario(const std::string& path, Scenario& out, std::string& error);
bool parse_scenario(const std::string& json_text, const std::string& source_name, Scenario& out, std::string& error);

}  // namespace fleet::sim
