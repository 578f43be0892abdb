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

/// What the fleet does with a handoff target that lies inside or next to an obstacle.
enum class TargetPolicy : std::uint8_t { Stop, Project, Reach };

/// Monitored mode: the monitor's advice policy (firmware/nodes, paper Table 2 "proactive adjustment").
struct AdviceSpec {
    std::string formula = "phi3";   ///< formula whose per-UGV robustness drives the advice (a name of the spec)
    double warning_level_m = 0.5;   ///< advise when a UGV's robustness is below this ...
    double horizon_s = 3.0;         ///< ... or is predicted to reach 0 within this horizon
    double clear_level_m = 1.0;     ///< hysteresis: clear only above this (> warning_level_m)
    int trend_ticks = 10;           ///< samples in the least-squares trend (2..16)
    double margin_max_m = 0.4;      ///< extra obstacle margin asked for (0..2.5, the CAN field's range)
    double margin_rate_mps = 0.25;  ///< ramp rate of that margin
    double barrier_floor_m = 0.02;  ///< ramping keeps the barrier at the current state >= this
    double gamma_scale = 0.5;       ///< class-K gain multiplier when critical, (0, 1]
};

/// Seeded measurement noise and disturbances (0 = exact). Nodes see them only through frames.
struct NoiseSpec {
    double position_sd_m = 0;           ///< per axis on every UAV_State/UGV_State sent (the true state is unchanged)
    double disturbance_sd_mps = 0;      ///< per axis on each vehicle's applied command, after the plant's clamp
    double obstacle_position_sd_m = 0;  ///< per axis on the obstacle centre of each SIM_ObstacleSense
};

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
                                   ///< (the loader keeps it equal to advice.warning_level_m)
    AdviceSpec advice;
    TargetPolicy target_in_obstacle = TargetPolicy::Stop;
    double target_clearance_m = 0.05;  ///< added to r_o + margin when checking a handoff target
    NoiseSpec noise;
    int node_timeout_ms = 2000;    ///< lockstep: how long the time master waits for a node's frames

    int ticks_to_tc() const { return static_cast<int>(t_c_s * 1000.0 / tick_period_ms + 0.5); }
    int ticks_to_tf() const { return static_cast<int>(t_f_s * 1000.0 / tick_period_ms + 0.5); }
};

/// Parses and validates; on failure returns false with a message like
/// "paper.json: obstacles[2].r: must be > 0 (got -1)".
bool load_scenario(const std::string& path, Scenario& out, std::string& error);
bool parse_scenario(const std::string& json_text, const std::string& source_name, Scenario& out, std::string& error);

}  // namespace fleet::sim
