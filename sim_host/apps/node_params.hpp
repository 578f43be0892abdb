#pragma once
#include <cstring>

// Node configurations from a scenario: what every node process and the in-process
// mission hand to the firmware nodes.
#include "nodes/monitor_node.hpp"
#include "nodes/uav_node.hpp"
#include "nodes/ugv_node.hpp"
#include "scenario/scenario.hpp"

namespace fleet::sim {

/// Fleet sizes and the SYNC tick that ends the mission (SimCore: t_f's tick + 1).
inline nodes::MissionBounds mission_bounds(const Scenario& s) {
    nodes::MissionBounds m;
    m.uavs = static_cast<std::uint8_t>(s.uavs);
    m.ugvs = static_cast<std::uint8_t>(s.ugvs);
    m.end_tick = static_cast<std::uint32_t>(s.ticks_to_tf() + 1);
    return m;
}

inline nodes::UavNodeConfig uav_config(const Scenario& s, int index) {
    nodes::UavNodeConfig c;
    c.uav_index = static_cast<std::uint8_t>(index);
    c.mission = mission_bounds(s);
    c.coverage = s.coverage;
    return c;
}

inline planner::PlannerParams planner_params(const Scenario& s) {
    planner::PlannerParams p = s.planner;
    p.reach_target_in_obstacle = s.target_in_obstacle == TargetPolicy::Reach;
    return p;
}

inline nodes::UgvNodeConfig ugv_config(const Scenario& s, int index) {
    nodes::UgvNodeConfig c;
    c.ugv_index = static_cast<std::uint8_t>(index);
    c.planner = planner_params(s);
    c.mission = mission_bounds(s);
    return c;
}

inline nodes::MonitorNodeConfig monitor_config(const Scenario& s) {
    nodes::MonitorNodeConfig c;
    c.uavs = static_cast<std::uint8_t>(s.uavs);
    c.ugvs = static_cast<std::uint8_t>(s.ugvs);
    c.signals = static_cast<std::uint8_t>(s.signals.size());
    c.obstacles = static_cast<std::uint8_t>(s.obstacles.size());
    for (std::size_t k = 0; k < s.signals.size() && k < nodes::MonitorNodeConfig::kMaxSignals; ++k) {
        c.signal[k] = {static_cast<float>(s.signals[k].x_m), static_cast<float>(s.signals[k].y_m),
                       static_cast<float>(s.signals[k].sigma_m)};
    }
    for (std::size_t k = 0; k < s.obstacles.size() && k < nodes::MonitorNodeConfig::kMaxObstacles; ++k) {
        const ObstacleSpec& o = s.obstacles[k];
        c.obstacle[k] = {static_cast<float>(o.x_m), static_cast<float>(o.y_m), static_cast<float>(o.radius_m),
                         static_cast<float>(o.vel_x_mps), static_cast<float>(o.vel_y_mps)};
    }
    c.monitored = s.monitor_mode == MonitorMode::Monitored;
    std::strncpy(c.advice_formula, s.advice.formula.c_str(), sizeof c.advice_formula - 1);
    c.advice_formula[sizeof c.advice_formula - 1] = '\0';
    guidance::AdviceParams& a = c.advice;
    a.warning_level_m = static_cast<float>(s.advice.warning_level_m);
    a.clear_level_m = static_cast<float>(s.advice.clear_level_m);
    a.horizon_s = static_cast<float>(s.advice.horizon_s);
    a.trend_ticks = static_cast<std::uint8_t>(s.advice.trend_ticks);
    a.margin_max_m = static_cast<float>(s.advice.margin_max_m);
    a.margin_rate_mps = static_cast<float>(s.advice.margin_rate_mps);
    a.barrier_floor_m = static_cast<float>(s.advice.barrier_floor_m);
    a.gamma_scale = static_cast<float>(s.advice.gamma_scale);
    const planner::PlannerParams p = planner_params(s);
    a.base_margin_m = planner::slack_intrusion_m(p, 1.0f) + p.margin_m;  // what the UGV's barrier already keeps
    a.period_s = static_cast<float>(s.tick_period_ms) / 1000.0f;
    c.correct_targets = s.target_in_obstacle == TargetPolicy::Project;
    c.target_clearance_m = static_cast<float>(s.target_clearance_m);
    c.reach_epsilon_m = static_cast<float>(s.epsilon_m);
    c.t_f_s = static_cast<float>(s.t_f_s);
    c.end_tick = mission_bounds(s).end_tick;
    return c;
}

}  // namespace fleet::sim
