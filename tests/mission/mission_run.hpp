#pragma once
// In-process mission runs the mission tests share: a scenario of sim_host/scenarios by file
// name, and a run that must complete. Include it last (it includes CppUTest, whose
// leak-detection macros redefine new).
#include <string>

#include "inproc/inproc_mission.hpp"
#include "scenario/scenario.hpp"

#include "CppUTest/TestHarness.h"

namespace fleet::test {

/// FLEET_SCENARIO_DIR/<file>, loaded; a load error fails the test with the loader's message.
inline sim::Scenario scenario_file(const std::string& file) {
    sim::Scenario s;
    std::string error;
    CHECK_TEXT(sim::load_scenario(std::string(FLEET_SCENARIO_DIR) + "/" + file, s, error), error.c_str());
    return s;
}

/// One in-process mission; a run that does not complete fails the test with its error.
inline sim::MissionResult run_inproc(const sim::Scenario& s, const sim::InProcessOptions& opt) {
    sim::MissionResult r;
    sim::InProcessMission m(s, opt);
    std::string error;
    CHECK_TEXT(m.run(r, error), error.c_str());
    return r;
}

}  // namespace fleet::test
