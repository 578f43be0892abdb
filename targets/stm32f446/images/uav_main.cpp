// UAV node image for the Nucleo-F446RE: UavNode<100> (1 m grid) with the scenario's
// coverage parameters, index FLEET_IMAGE_NODE_INDEX (CMake: FLEET_STM32F446_NODE_INDEX).
#include "coverage/coverage_params.hpp"
#include "images/image_loop.hpp"
#include "fleet_image/node_configs.hpp"
#include "images/static_instance.hpp"

namespace {
constexpr std::uint8_t kIndex = FLEET_IMAGE_NODE_INDEX;
static_assert(kIndex < fleet::image::kUavs, "FLEET_STM32F446_NODE_INDEX is not a UAV of the scenario");
fleet::image::StaticInstance<fleet::nodes::UavNode<100>> g_node;
}  // namespace

int main() {
    const fleet::nodes::UavNodeConfig config = fleet::image::uav_config(kIndex);
    fleet::image::run_vehicle(g_node, kIndex, config, fleet::coverage::params_valid(config.coverage));
}
