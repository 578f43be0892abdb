#pragma once
// Node configurations from a scenario: what every node process and the in-process
// mission hand to the firmware nodes.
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

}  // namespace fleet::sim
