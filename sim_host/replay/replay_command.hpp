#pragma once
// fleet_monitor --replay LOG --scenario FILE --out DIR [--spec FILE] [--formulas a,b]
//               [--strict] [--transcribe]
// Offline monitoring of a recorded bus (README of this folder). Exit 0: outputs complete,
// log clean; 4: outputs complete, but the log had bad lines (reported and counted) or ended
// before the monitor's final report; 2: nothing written (usage, unreadable or unusable
// input, with --strict the first bad line).
#include "apps/cli_args.hpp"

namespace fleet::sim {

int replay_monitor_command(const CliArgs& args);

}  // namespace fleet::sim
