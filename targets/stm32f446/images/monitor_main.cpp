// SaSTL monitor image for the Nucleo-F446RE. The spec is compiled on the host at build time
// (images/mission_spec.hpp) and lives in flash. Like the host monitor process, the image
// hears every frame (no acceptance filter). The engine's state is kMonitorCells cells (CMake
// FLEET_STM32F446_MONITOR_CELLS); too few is a fault with the number needed in
// fleet_image_status.monitor_cells_required, not a crash: the image then only drains frames.
#include "images/image_loop.hpp"
#include "images/mission_spec.hpp"
#include "fleet_image/node_configs.hpp"
#include "images/static_instance.hpp"

namespace {
using Node = fleet::nodes::MonitorNode;
fleet::image::StaticInstance<Node> g_node;
fleet::monitor::Cell g_cells[fleet::image::kMonitorCells];
}  // namespace

int main() {
    fleet::image::bring_up(0, nullptr, 0);  // every frame
    Node& node = g_node.emplace(fleet::image::monitor_config(), fleet::generated::kMissionSpec, stm32f446::board::can(),
                                stm32f446::board::clock(), g_cells, fleet::image::kMonitorCells);
    fleet_image_status.monitor_cells_required = node.engine().cells_required();
    if (node.begin_status() != fleet::monitor::EngineStatus::Ok) {
        fleet_image_status.faults |= fleet::image::kFaultEngine;
        fleet::image::run<Node>(nullptr);
    }
    fleet::image::run(&node);
}
