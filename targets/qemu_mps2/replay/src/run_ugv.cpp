#include "replay/replay_run.hpp"

namespace fleet::replay {

RunStatus run_ugv(const ReplayConfig& config, ReplayReader& input, ReplayWriter& output, ReplayWriter& steps,
                  const hal::Clock& cpu_clock, RunReport& report) {
    return run_vehicle<nodes::UgvNode>(Role::Ugv, config.ugv, config, input, output, steps, cpu_clock, report);
}

}  // namespace fleet::replay
