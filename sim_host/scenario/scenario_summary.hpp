#pragma once
// Writes OUT_DIR/scenario.json: the scenario as run (seed, fleet, signals, obstacles,
// times), in the form tools/plots reads.
#include <string>

#include "scenario/scenario.hpp"

namespace fleet::sim {

bool write_scenario_summary(const Scenario& s, const std::string& dir, std::string& error);

}  // namespace fleet::sim
