#pragma once
// Node configurations from a scenario: what every node process and the in-process
// mission hand to the firmware nodes.
#include "nodes/monitor_node.hpp"
#include "nodes/uav_node.hpp"
#include "nodes/ugv_node.hpp"
#include "scenario/scenario.hpp"

namespace fleet::sim {

inline nodes::UavNodeConfig uav_config(const Scenario& s, int index) {
    nodes::UavNodeConfig c;
    c.uav_index = static_cast<std::uint8_t>(index);
    c.coverage = s.coverage;
    return c;
}

inline nodes::UgvNodeConfig ugv_config(const Scenario& s, int index) {
    nodes::UgvNodeConfig c;
    c.ugv_index = static_cast<std::uint8_t>(index);
    c.planner = s.planner;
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
    c.warning_level_m = static_cast<float>(s.warning_level_m);
    return c;
}

}  // namespace fleet::sim
