#include "replay/replay_run.hpp"

namespace fleet::replay {

// UavNode<100>: the 1 m quadrature grid on the 100 m square (the fleet_node configuration).
RunStatus run_uav(const ReplayConfig& config, ReplayReader& input, ReplayWriter& output, ReplayWriter& steps,
                  const hal::Clock& cpu_clock, RunReport& report) {
    return run_vehicle<nodes::UavNode<100>>(Role::Uav, config.uav, config, input, output, steps, cpu_clock, report);
}

}  // namespace fleet::replay
