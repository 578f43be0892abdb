#pragma once
// What the replay tests share: a recorded in-process mission and fleet_monitor --replay
// called as its command line would.
#include <string>
#include <vector>

#include "apps/cli_args.hpp"
#include "inproc/inproc_mission.hpp"
#include "mission_files.hpp"
#include "replay/replay_command.hpp"
#include "scenario/scenario.hpp"

namespace fleet::test {

inline std::string scenario_path(const char* name) { return std::string(FLEET_SCENARIO_DIR) + "/" + name; }

/// Runs the scenario in one process with its bus log into FLEET_TEST_OUT_DIR/<tag>; "" on failure.
inline std::string record_mission(const char* scenario, const std::string& tag, std::string& error) {
    sim::Scenario s;
    if (!sim::load_scenario(scenario_path(scenario), s, error)) return "";
    const std::string dir = fresh_dir(tag);
    sim::InProcessOptions opt;
    opt.out_dir = dir;
    sim::InProcessMission m(s, opt);
    sim::MissionResult r;
    return m.run(r, error) ? dir : "";
}

/// fleet_monitor with these arguments after the program name; its exit status.
inline int fleet_monitor(std::vector<std::string> args) {
    std::vector<char*> argv{const_cast<char*>("fleet_monitor")};
    for (std::string& a : args) argv.push_back(&a[0]);
    argv.push_back(nullptr);
    return sim::replay_monitor_command(sim::CliArgs(static_cast<int>(argv.size() - 1), argv.data()));
}

}  // namespace fleet::test
