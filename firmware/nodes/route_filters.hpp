#pragma once
// A vehicle's acceptance filters, from the CAN plan's routes (fleet_can/routes.hpp, generated
// from the DBC's receivers): the frames the node hears and no others reach its step code.
#include <cstdint>

#include "fleet_can/routes.hpp"
#include "hal/can_frame.hpp"

namespace fleet::nodes {

/// One filter per route, for vehicle `index`: its own instance's ID exactly (e.g. the SIM's
/// sensing frames for UAV i), or the family's whole block of IDs (every UAV's detections).
inline void route_filters(const can::Route* routes, std::uint8_t count, std::uint8_t index, hal::CanFilter* out) {
    for (std::uint8_t k = 0; k < count; ++k) {
        const can::Route& r = routes[k];
        out[k] = r.own_instance ? hal::CanFilter{r.base_id + index, can::kExactIdMask, false}
                                : hal::CanFilter{r.base_id, r.family_mask, false};
    }
}

}  // namespace fleet::nodes
