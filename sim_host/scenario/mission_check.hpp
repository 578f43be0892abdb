#pragma once
// What the rest of the system must be able to carry, checked before a run touches any output:
// the spec compiles and the monitor's engine fits its cells for this mission length and tick
// (Engine::begin), the advice formula is in the spec, every start position lies in the CAN
// position range, and the number of formulas fits the CAN plan.
#include <string>

#include "scenario/scenario.hpp"

namespace fleet::sim {

/// False with "FILE: reason" in `error` when the scenario (with the spec at spec_path) cannot run.
bool check_mission(const Scenario& s, const std::string& scenario_path, const std::string& spec_path,
                   std::string& error);

}  // namespace fleet::sim
