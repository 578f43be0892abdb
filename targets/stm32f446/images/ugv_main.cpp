// UGV node image for the Nucleo-F446RE: UgvNode with the scenario's planner parameters,
// index FLEET_IMAGE_NODE_INDEX (CMake: FLEET_STM32F446_NODE_INDEX).
#include "images/image_loop.hpp"
#include "fleet_image/node_configs.hpp"
#include "images/static_instance.hpp"
#include "planner/planner_params.hpp"

namespace {
constexpr std::uint8_t kIndex = FLEET_IMAGE_NODE_INDEX;
static_assert(kIndex < fleet::image::kUgvs, "FLEET_STM32F446_NODE_INDEX is not a UGV of the scenario");
fleet::image::StaticInstance<fleet::nodes::UgvNode> g_node;
}  // namespace

int main() {
    const fleet::nodes::UgvNodeConfig config = fleet::image::ugv_config(kIndex);
    fleet::image::run_vehicle(g_node, kIndex, config, fleet::planner::params_valid(config.planner));
}
